#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// DFSPH, step 1 of a substep ("compute_forces"): the non-pressure accelerations (gravity and,
// when a fluid has viscosity, Morris 1997's physical viscosity; with surface tension Akinci et
// al. 2013's cohesion and curvature terms, sph_solver.glsl, the normals in pred from
// sph_density_factor.comp) and the warm start of the
// density solve (half the previous substep's kappa, Bender & Koschier 2015):
//     v* = v + dt (g + a_visc + a_p(kappa / 2)).
// The lists, theta and the cached gradients are those built at the end of the previous
// substep. Writes v* to vel (or, with viscosity, which reads the neighbours' v, to aux: the
// host copies it to vel), the substep's start velocity to acc (the exported acceleration is
// (v_end - v_start) / dt) and starts dv_wall.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool VISCOSITY = false;
layout(constant_id = 3) const bool SURFACE = false;   // some fluid has surface tension
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loop's pressure columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the
// lists, 1 V0, 2 kappa, 3 the cached gradients (surface tension and viscosity, when on, still
// read theirs by address).
#define SPH_TEXELS
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_kappa;
layout(set = 0, binding = 3, VEC2_TEXELS) uniform readonly imageBuffer t_grad;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i], vi = pc.sys.vel.v[i];
    float rho0_i = rest_density(i), m_i = pc.sys.mass.v[i];
    float ki = 0.5 * pc.sys.kappa.v[i];
    vec2 a = pc.sys.gravity, ap = vec2(0.0), aw = vec2(0.0);
    float work = 0.0;
    float mu_i = VISCOSITY ? pc.sys.fluids.f[pc.sys.fluid.v[i]].viscosity : 0.0;
    float rho_i = rho0_i * pc.sys.theta.v[i];
    vec2 ni = SURFACE ? pc.sys.pred.v[i] : vec2(0.0);
    float theta_i = pc.sys.theta.v[i];
    FLUID_TEXELS_BEGIN(i, j, k)
        vec2 g = TEXEL_VEC2(t_grad, k);
        ap += imageLoad(t_volume, int(j)).r * (ki + 0.5 * imageLoad(t_kappa, int(j)).r) * g;
        if (SURFACE) {
            vec2 d = xi - pc.sys.pos.v[j];
            float r = length(d);
            if (r > 0.0) a += surface_pair(i, j, d, r, ni, theta_i);
        }
        if (VISCOSITY) {
            float mu_j = pc.sys.fluids.f[pc.sys.fluid.v[j]].viscosity;
            if (mu_i + mu_j > 0.0) {
                vec2 d = xi - pc.sys.pos.v[j];
                float rho_j = rest_density(j) * pc.sys.theta.v[j];
                a += (pc.sys.mass.v[j] * (mu_i + mu_j) / (rho_i * rho_j) * dot(d, g) / (dot(d, d) + pc.sys.eta2)) *
                     (vi - pc.sys.vel.v[j]);
            }
        }
    FLUID_END
    if (ki != 0.0) {
        BOUNDARY_BEGIN(i, b, k)
            vec2 ab = -(pc.sys.wall_factor * ki * pc.sys.bvol.v[b] / rho0_i) * pc.sys.nbr_grad.v[k];
            aw += ab;
            work += m_i * pc.dt * dot(ab, pc.sys.bvel.v[b]);
        BOUNDARY_END
    }
    vec2 v = vi + pc.dt * (a - ap / rho0_i + aw);
    pc.sys.acc.v[i] = vi;
    pc.sys.dv_wall.v[i] = pc.dt * aw;
    pc.sys.work.v[i] += work;
    if (VISCOSITY) pc.sys.aux.v[i] = v;
    else pc.sys.vel.v[i] = v;
    check_finite(v.x + v.y);
}
