#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// PBF, the end of the iterations ("update_velocity"): v = (x* - x) / dt from the final
// positions P and the substep's start positions (pred), Coulomb friction against the
// boundary's correction impulse, x = x*; the exported density rho0 theta and pressure
// p = -theta^2 sum(lambda) / (V0 dt^2); then kill zones, statistics, the CFL flag.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER Vec2s P; } pc;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 x = pc.P.v[i], x0 = pc.sys.pred.v[i];
    vec2 v = (x - x0) / pc.dt;
    vec2 vb = boundary_velocity(i, x);
    vec2 vf = coulomb(v, pc.sys.dv_wall.v[i], vb);
    pc.sys.work.v[i] += pc.sys.mass.v[i] * dot(vf - v, vb);
    v = vf;
    float theta = pc.sys.theta.v[i];
    float kappa = -pc.sys.kappa.v[i] / (pc.sys.volume.v[i] * pc.dt * pc.dt);
    pc.sys.pos.v[i] = x;
    pc.sys.vel.v[i] = v;
    pc.sys.density.v[i] = rest_density(i) * theta;
    pc.sys.pressure.v[i] = kappa * theta * theta;
    vec2 a = (v - pc.sys.acc.v[i]) / pc.dt;
    if (pc.sys.xsph <= 0.0) pc.sys.acc.v[i] = a;   // else filter_velocity, after XSPH
    check_finite(x.x + x.y + v.x + v.y + kappa);
    finish_particle(i, x, v, a, length(x - x0));
}
