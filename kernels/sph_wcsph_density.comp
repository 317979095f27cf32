#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// WCSPH ("compute_density"): theta_i = rho_i / rho0_i from the density sum the scene chose
// (particles.density_sum, docs/kernels.md "Multi-fluid interfaces"), V0 = m / rho0:
//   0 rest volume:    theta_i = V0_i W(0) + sum_j V0_j W_ij + sum_b V_b W_ib
//   1 number density: theta_i = V0_i (W(0) + sum_j W_ij) + sum_b V_b W_ib  (Solenthaler &
//                     Pajarola 2008: delta_i = sum_j W_ij, rho_i = m_i delta_i)
//   2 mass density:   theta_i = (m_i W(0) + sum_j m_j W_ij) / rho0_i + sum_b V_b W_ib
// and Tait's equation of state with the speed of sound c0 (Monaghan 1994; Becker & Teschner
// 2007), clamped at 0: p = max(B (theta^7 - 1), 0), B = rho0 c0^2 / 7; kappa = p / theta^2.
// With surface tension, also the normal n_i = h sum_j V0_j gradW_ij (sph_solver.glsl) into pred.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const uint DENSITY_SUM = 0u;
layout(constant_id = 3) const bool SURFACE = false;   // some fluid has surface tension
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loops' columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 the positions, 2 V0, 3 the masses.
#define SPH_TEXELS
layout(set = 0, binding = 1, VEC2_TEXELS) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_mass;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i];
    float theta;
    const SphKernel kc = kernel_constants();
    if (DENSITY_SUM == 0u) {
        theta = pc.sys.volume.v[i] * W_k(0.0, kc);
        FLUID_TEXELS_BEGIN(i, j, k)
            theta += imageLoad(t_volume, int(j)).r * W_k(length(xi - TEXEL_VEC2(t_pos, j)), kc);
        FLUID_END
    } else if (DENSITY_SUM == 1u) {
        float delta = W_k(0.0, kc);
        FLUID_TEXELS_BEGIN(i, j, k)
            delta += W_k(length(xi - TEXEL_VEC2(t_pos, j)), kc);
        FLUID_END
        theta = pc.sys.volume.v[i] * delta;
    } else {
        float rho = pc.sys.mass.v[i] * W_k(0.0, kc);
        FLUID_TEXELS_BEGIN(i, j, k)
            rho += imageLoad(t_mass, int(j)).r * W_k(length(xi - TEXEL_VEC2(t_pos, j)), kc);
        FLUID_END
        theta = rho / rest_density(i);
    }
    BOUNDARY_BEGIN(i, b, k)
        theta += pc.sys.bvol.v[b] * W_k(length(xi - pc.sys.bpos.v[b]), kc);
    BOUNDARY_END
    if (SURFACE) {
        vec2 n = vec2(0.0);
        FLUID_TEXELS_BEGIN(i, j, k)
            n += imageLoad(t_volume, int(j)).r * grad_k(xi - TEXEL_VEC2(t_pos, j), kc);
        FLUID_END
        pc.sys.pred.v[i] = pc.sys.h * n;
    }
    float rho0 = rest_density(i);
    float t2 = theta * theta, t4 = t2 * t2;
    float p = max(rho0 * pc.sys.c0 * pc.sys.c0 / 7.0 * (t4 * t2 * theta - 1.0), 0.0);
    pc.sys.theta.v[i] = theta;
    pc.sys.kappa.v[i] = p / t2;
    pc.sys.density.v[i] = rho0 * theta;
    pc.sys.pressure.v[i] = p;
    check_finite(theta + p);
}
