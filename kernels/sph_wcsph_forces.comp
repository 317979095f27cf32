#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// WCSPH ("compute_forces"): gravity, the consistent symmetric pressure force of the scene's
// density sum (kappa = p / theta^2, wall factor gamma, Akinci 2012; docs/kernels.md
// "Multi-fluid interfaces"), the fluid part
//   0 rest volume:    a^p_i = -(1/rho0_i) sum_j V0_j (kappa_i + kappa_j) gradW_ij
//   1 number density: a^p_i = -(1/m_i) sum_j (V0_i^2 kappa_i + V0_j^2 kappa_j) gradW_ij
//                     (= -(1/m_i) sum_j (p_i/delta_i^2 + p_j/delta_j^2) gradW_ij, S&P 2008)
//   2 mass density:   a^p_i = -sum_j m_j (kappa_i/rho0_i^2 + kappa_j/rho0_j^2) gradW_ij
// and in every form the wall part -(gamma kappa_i / rho0_i) sum_b V_b gradW_ib,
// Monaghan's artificial viscosity for approaching pairs (v_ij.x_ij < 0; alpha, beta = 0,
// smoothing length hs = h/2):
//   mu_ij = hs v_ij.x_ij / (r^2 + 0.01 hs^2),  Pi_ij = -alpha c0 mu_ij / rho_bar_ij,
//   a_i -= sum_j m_j Pi_ij gradW_ij   (not against boundary particles: free slip),
// and, with viscosity, Morris 1997; with surface tension Akinci et al. 2013's cohesion and
// curvature terms (sph_solver.glsl "surface tension", the normals in pred).
// dv_wall = dt times the boundary part (friction).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool VISCOSITY = false;
layout(constant_id = 3) const uint DENSITY_SUM = 0u;   // as sph_wcsph_density.comp
layout(constant_id = 4) const bool SURFACE = false;    // some fluid has surface tension
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 the positions, 2 V0, 3 kappa (p/theta^2), 4 the velocities, 5 theta, 6 the masses
// (viscosity and surface tension, when on, still read theirs by address).
#define SPH_TEXELS
layout(set = 0, binding = 1, VEC2_TEXELS) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_kappa;
layout(set = 0, binding = 4, VEC2_TEXELS) uniform readonly imageBuffer t_vel;
layout(set = 0, binding = 5, r32f) uniform readonly imageBuffer t_theta;
layout(set = 0, binding = 6, r32f) uniform readonly imageBuffer t_mass;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i], vi = pc.sys.vel.v[i];
    float rho0_i = rest_density(i), ki = pc.sys.kappa.v[i];
    float rho_i = rho0_i * pc.sys.theta.v[i];
    float mu_i = VISCOSITY ? pc.sys.fluids.f[pc.sys.fluid.v[i]].viscosity : 0.0;
    float hs = 0.5 * pc.sys.h;
    float vi2 = pc.sys.volume.v[i] * pc.sys.volume.v[i];   // number density: V0_i^2
    float ki_m = ki / (rho0_i * rho0_i);                    // mass density: p_i / rho_i^2
    vec2 ap = vec2(0.0), a = pc.sys.gravity;
    vec2 ni = SURFACE ? pc.sys.pred.v[i] : vec2(0.0);
    float theta_i = pc.sys.theta.v[i];
    const SphKernel kc = kernel_constants();
    FLUID_TEXELS_BEGIN(i, j, k)
        vec2 d = xi - TEXEL_VEC2(t_pos, j);
        float r = length(d);
        if (r > 0.0) {
            vec2 g = (dW_k(r, kc) / r) * d;
            float kj = imageLoad(t_kappa, int(j)).r, m_j = imageLoad(t_mass, int(j)).r;
            if (DENSITY_SUM == 0u) {
                ap += imageLoad(t_volume, int(j)).r * (ki + kj) * g;
            } else if (DENSITY_SUM == 1u) {
                float vj = imageLoad(t_volume, int(j)).r;
                ap += (vi2 * ki + vj * vj * kj) * g;
            } else {
                float r0j = rest_density(j);
                ap += (m_j * (ki_m + kj / (r0j * r0j))) * g;
            }
            vec2 vij = vi - TEXEL_VEC2(t_vel, j);
            float vx = dot(vij, d);
            float rho_j = rest_density(j) * imageLoad(t_theta, int(j)).r;
            if (vx < 0.0 && pc.sys.alpha > 0.0) {
                float mu = hs * vx / (r * r + 0.01 * hs * hs);
                float Pi = -pc.sys.alpha * pc.sys.c0 * mu / (0.5 * (rho_i + rho_j));
                a -= (m_j * Pi) * g;
            }
            if (VISCOSITY) {
                float mu_j = pc.sys.fluids.f[pc.sys.fluid.v[j]].viscosity;
                if (mu_i + mu_j > 0.0)
                    a += (m_j * (mu_i + mu_j) / (rho_i * rho_j) * dot(d, g) / (r * r + pc.sys.eta2)) * vij;
            }
            if (SURFACE) a += surface_pair(i, j, d, r, ni, theta_i);
        }
    FLUID_END
    vec2 aw = vec2(0.0);
    float work = 0.0, m_i = pc.sys.mass.v[i];
    if (ki != 0.0) {
        BOUNDARY_BEGIN(i, b, k)
            vec2 ab = -(pc.sys.wall_factor * ki * pc.sys.bvol.v[b] / rho0_i) * grad_k(xi - pc.sys.bpos.v[b], kc);
            aw += ab;
            work += m_i * pc.dt * dot(ab, pc.sys.bvel.v[b]);
        BOUNDARY_END
    }
    if (DENSITY_SUM == 0u) ap /= rho0_i;
    else if (DENSITY_SUM == 1u) ap /= pc.sys.mass.v[i];
    a += aw - ap;
    pc.sys.acc.v[i] = a;
    pc.sys.dv_wall.v[i] = pc.dt * aw;
    pc.sys.work.v[i] += work;
    check_finite(a.x + a.y);
}
