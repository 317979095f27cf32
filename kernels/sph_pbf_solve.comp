#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// PBF, one iteration's constraint ("solve_density", Macklin & Müller 2013 eq. 1-11 on the
// rest-volume density with per-particle mass): at the positions P of this iteration,
//   theta_i = V0_i W(0) + sum_j V0_j W_ij + sum_b V_b W_ib,  C_i = max(theta_i - 1, 0),
//   grad_i C_i = g_i = sum_j V0_j gradW_ij + sum_b V_b gradW_ib,  grad_j C_i = -V0_j gradW_ij,
//   lambda_i = -C_i / (w_i |g_i|^2 + sum_j w_j V0_j^2 |gradW_ij|^2 + eps),  w = 1/m.
// (w_j and V0_j in the neighbour term: a thinned particle moves in proportion to 1/m.)
// Writes lambda to factor and adds it to the substep's sum (kappa, the pressure readout).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER Vec2s P; } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 the positions P, 2 V0, 3 the masses.
#define SPH_TEXELS
layout(set = 0, binding = 1, VEC2_TEXELS) uniform readonly imageBuffer t_P;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_mass;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.P.v[i];
    const SphKernel kc = kernel_constants();
    float theta = pc.sys.volume.v[i] * W_k(0.0, kc), sum = 0.0;
    vec2 g = vec2(0.0);
    FLUID_TEXELS_BEGIN(i, j, k)
        vec2 d = xi - TEXEL_VEC2(t_P, j);
        float r = length(d);
        float V0_j = imageLoad(t_volume, int(j)).r;
        theta += V0_j * W_k(r, kc);
        if (r > 0.0) {
            float dw = dW_k(r, kc);
            g += (V0_j * dw / r) * d;
            sum += V0_j * V0_j * dw * dw / imageLoad(t_mass, int(j)).r;
        }
    FLUID_END
    BOUNDARY_BEGIN(i, b, k)
        vec2 d = xi - pc.sys.bpos.v[b];
        float r = length(d);
        theta += pc.sys.bvol.v[b] * W_k(r, kc);
        if (r > 0.0) g += (pc.sys.bvol.v[b] * dW_k(r, kc) / r) * d;
    BOUNDARY_END
    float C = max(theta - 1.0, 0.0);
    float lambda = -C / (dot(g, g) / pc.sys.mass.v[i] + sum + pc.sys.eps_pbf);
    pc.sys.theta.v[i] = theta;
    pc.sys.factor.v[i] = lambda;
    pc.sys.kappa.v[i] += lambda;
    check_finite(theta + lambda);
}
