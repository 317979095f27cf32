#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// DFSPH, after the neighbour lists at the new positions ("compute_density_factor"): per list
// entry the cached gradient gradW_ij (the solves keep positions fixed); the rest-volume density
//   theta_i = V0_i W(0) + sum_j V0_j W_ij + sum_b V_b W_ib
// and the diagonal (theta*_i changes by -dt^2 kappa_i D_i when kappa_i alone acts)
//   D_i = (g^f + gamma g^b).(g^f + g^b) / rho0_i + V0_i sum_j V0_j |gradW_ij|^2 / rho0_j,
//   g^f = sum_j V0_j gradW_ij, g^b = sum_b V_b gradW_ib;
// the exported density rho0 theta and pressure kappa theta^2 (the density solve's kappa); and
// the warm start of the divergence solve: v += dt a_p(kappa_v / 2) (not with extra = 1: the
// lists rebuilt at the start of a frame, after the host's writes, change no velocity).
// With surface tension, also the normal n_i = h g^f (sph_solver.glsl) into pred.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool SURFACE = false;   // some fluid has surface tension
// Every fluid has the same rest density: rho0_j is rho0_i, with no per-pair load of j's fluid
// (two loads by address a pair, which llvmpipe runs lane by lane).
layout(constant_id = 3) const bool ONE_REST_DENSITY = false;
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 V0, 2 the positions, 3 kappa_v, 4 the gradients it caches (written).
#define SPH_TEXELS
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 2, VEC2_TEXELS) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_kappa_v;
layout(set = 0, binding = 4, VEC2_TEXELS) uniform writeonly imageBuffer t_grad;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i];
    float rho0_i = rest_density(i), V0_i = pc.sys.volume.v[i];
    const SphKernel kc = kernel_constants();
    float theta = V0_i * W_k(0.0, kc), sum = 0.0;
    vec2 gf = vec2(0.0), gb = vec2(0.0), ap = vec2(0.0);
    float kv = 0.5 * pc.sys.kappa_v.v[i];
    FLUID_TEXELS_BEGIN(i, j, k)
        vec2 d = xi - TEXEL_VEC2(t_pos, j);
        float r = length(d);
        vec2 g = r > 0.0 ? (dW_k(r, kc) / r) * d : vec2(0.0);
        STORE_VEC2(t_grad, k, g);
        float V0_j = imageLoad(t_volume, int(j)).r;
        theta += V0_j * W_k(r, kc);
        gf += V0_j * g;
        sum += V0_j * dot(g, g) / (ONE_REST_DENSITY ? rho0_i : rest_density(j));
        ap += V0_j * (kv + 0.5 * imageLoad(t_kappa_v, int(j)).r) * g;
    FLUID_END
    vec2 aw = vec2(0.0);
    float work = 0.0, m_i = pc.sys.mass.v[i];
    BOUNDARY_BEGIN(i, b, k)
        vec2 d = xi - pc.sys.bpos.v[b];
        float r = length(d);
        vec2 g = r > 0.0 ? (dW_k(r, kc) / r) * d : vec2(0.0);
        pc.sys.nbr_grad.v[k] = g;
        float Vb = pc.sys.bvol.v[b];
        theta += Vb * W_k(r, kc);
        gb += Vb * g;
        vec2 ab = -(pc.sys.wall_factor * kv * Vb / rho0_i) * g;
        aw += ab;
        work += m_i * pc.dt * dot(ab, pc.sys.bvel.v[b]);
    BOUNDARY_END
    float D = dot(gf + pc.sys.wall_factor * gb, gf + gb) / rho0_i + V0_i * sum;
    D = max(D, pc.sys.d_floor);
    pc.sys.theta.v[i] = theta;
    if (SURFACE) pc.sys.pred.v[i] = pc.sys.h * gf;
    pc.sys.factor.v[i] = D;
    pc.sys.density.v[i] = rho0_i * theta;
    pc.sys.pressure.v[i] = pc.sys.kappa.v[i] * theta * theta;
    if (pc.extra == 1u) {
        check_finite(theta + D);
        return;
    }
    vec2 v = pc.sys.vel.v[i] + pc.dt * (aw - ap / rho0_i);
    pc.sys.vel.v[i] = v;
    pc.sys.dv_wall.v[i] += pc.dt * aw;
    pc.sys.work.v[i] += work;
    check_finite(theta + D + v.x + v.y);
}
