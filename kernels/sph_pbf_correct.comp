#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// PBF, one iteration's position correction ("apply_corrections", Jacobi; Macklin & Müller
// 2013 eq. 12-14): from the positions P and this iteration's lambda,
//   dx_i = w_i [ sum_j (lambda_i V0_j + lambda_j V0_i + s_ij) gradW_ij + lambda_i sum_b V_b gradW_ib ],
// with the tensile term s_ij = -(k / d_lat) (V0_i + V0_j)/2 (W_ij / W(dq))^4 (off at k = 0),
// Q_i = P_i + dx_i clamped out of the solids (P and Q alternate between iterations). The
// boundary part over dt joins dv_wall (friction in update_velocity), its work against a moving
// solid's boundary particles joins the monitor's budget.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER Vec2s P; Vec2s Q; float tensile; float inv_wdq; } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 the positions P, 2 V0, 3 the lambdas.
#define SPH_TEXELS
layout(set = 0, binding = 1, VEC2_TEXELS) uniform readonly imageBuffer t_P;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_lambda;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.P.v[i];
    float li = pc.sys.factor.v[i], V0_i = pc.sys.volume.v[i];
    vec2 dx = vec2(0.0), dxw = vec2(0.0);
    const SphKernel kc = kernel_constants();
    FLUID_TEXELS_BEGIN(i, j, k)
        vec2 d = xi - TEXEL_VEC2(t_P, j);
        float V0_j = imageLoad(t_volume, int(j)).r, s = 0.0;
        if (pc.tensile > 0.0) {
            float q = W_k(length(d), kc) * pc.inv_wdq, q2 = q * q;
            s = -pc.tensile * 0.5 * (V0_i + V0_j) * (q2 * q2);
        }
        dx += (li * V0_j + imageLoad(t_lambda, int(j)).r * V0_i + s) * grad_k(d, kc);
    FLUID_END
    float work = 0.0;
    if (li != 0.0) {
        BOUNDARY_BEGIN(i, b, k)
            vec2 db = (li * pc.sys.bvol.v[b]) * grad_k(xi - pc.sys.bpos.v[b], kc);
            dxw += db;
            work += dot(db, pc.sys.bvel.v[b]);
        BOUNDARY_END
    }
    float w = 1.0 / pc.sys.mass.v[i];
    vec2 x = xi + w * (dx + dxw);
    vec2 unused = vec2(0.0);
    clamp_to_fluid(i, x, unused, false);
    pc.Q.v[i] = x;
    pc.sys.dv_wall.v[i] += (w / pc.dt) * dxw;
    // A moving solid's work on the particle: the impulse m dxw_b / dt against its velocity
    // (the energy monitor's budget, as dfsph's apply_pressure counts it; m w = 1).
    if (work != 0.0) pc.sys.work.v[i] += work / pc.dt;
    check_finite(x.x + x.y);
}
