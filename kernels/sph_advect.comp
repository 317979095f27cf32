#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The move of the incompressible solvers:
//   INTEGRATE false ("advect", dfsph): x += dt v, with the velocity the density solve left;
//   INTEGRATE true ("integrate", wcsph): symplectic Euler v += dt a, Coulomb friction against
//        the boundary's pressure impulse dv_wall, x += dt v.
// Then the solid clamp (the last resort behind the boundary particles), kill zones, the
// statistics and the CFL flag (sph_solver.glsl finish_particle).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
// A specialization constant, not the push's `extra`: llvmpipe runs both sides of a push-constant
// branch, and wcsph's side walks the boundary neighbours (docs/architecture.md "Kernels on llvmpipe").
layout(constant_id = 2) const bool INTEGRATE = false;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 x = pc.sys.pos.v[i], v = pc.sys.vel.v[i];
    vec2 a;
    if (INTEGRATE) {
        a = pc.sys.acc.v[i];
        v += pc.dt * a;
        vec2 vb = boundary_velocity(i, x);
        vec2 vf = coulomb(v, pc.sys.dv_wall.v[i], vb);
        pc.sys.work.v[i] += pc.sys.mass.v[i] * dot(vf - v, vb);
        v = vf;
    } else {
        a = (v - pc.sys.acc.v[i]) / pc.dt;   // acc holds the substep's start velocity
    }
    // The CFL flag looks at the move the velocity makes, not at the clamp's: a particle the
    // host placed inside a solid (a block under the sponge's start) is put back onto its skin
    // by the clamp, which is no instability of the time step (Müller's integrate flags the
    // same |v| dt > h).
    float moved = pc.dt * length(v);
    x += pc.dt * v;
    clamp_to_fluid(i, x, v, true);
    pc.sys.pos.v[i] = x;
    pc.sys.vel.v[i] = v;
    check_finite(x.x + x.y + v.x + v.y);
    finish_particle(i, x, v, a, moved);
}
