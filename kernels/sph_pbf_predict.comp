#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// PBF, step 1 of a substep ("predict", Macklin & Müller 2013 Algorithm 1): the non-pressure
// accelerations (gravity; with viscosity, Morris 1997 over the lists of the previous substep)
// and the predicted position x* = x + dt (v + dt a), clamped out of the solids. Keeps x in
// pred and the start velocity in acc, writes x* to aux (the host copies it to pos: the
// viscosity sum reads the neighbours' x), and starts the multiplier sum and dv_wall.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool VISCOSITY = false;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i], vi = pc.sys.vel.v[i];
    vec2 a = pc.sys.gravity;
    if (VISCOSITY) {
        float mu_i = pc.sys.fluids.f[pc.sys.fluid.v[i]].viscosity;
        float rho_i = rest_density(i) * pc.sys.theta.v[i];
        FLUID_BEGIN(i, j, k)
            float mu_j = pc.sys.fluids.f[pc.sys.fluid.v[j]].viscosity;
            if (mu_i + mu_j > 0.0) {
                vec2 d = xi - pc.sys.pos.v[j];
                float rho_j = rest_density(j) * pc.sys.theta.v[j];
                a += (pc.sys.mass.v[j] * (mu_i + mu_j) / (rho_i * rho_j) * dot(d, grad_k(d)) / (dot(d, d) + pc.sys.eta2)) *
                     (vi - pc.sys.vel.v[j]);
            }
        FLUID_END
    }
    vec2 v = vi + pc.dt * a;
    vec2 x = xi + pc.dt * v;
    clamp_to_fluid(i, x, v, false);
    pc.sys.pred.v[i] = xi;
    pc.sys.acc.v[i] = vi;
    pc.sys.aux.v[i] = x;
    pc.sys.kappa.v[i] = 0.0;
    pc.sys.dv_wall.v[i] = vec2(0.0);
    check_finite(x.x + x.y);
}
