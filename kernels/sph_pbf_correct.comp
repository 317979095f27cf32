#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// PBF, one iteration's position correction ("apply_corrections", Jacobi): from the positions P
// and this iteration's lambda,
//   dx_i = w_i [ sum_j (lambda_i V0_j + lambda_j V0_i) gradW_ij + lambda_i sum_b V_b gradW_ib ],
// Q_i = P_i + dx_i clamped out of the solids (P and Q alternate between iterations). The
// boundary part over dt joins dv_wall (friction in update_velocity).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER Vec2s P; Vec2s Q; } pc;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.P.v[i];
    float li = pc.sys.factor.v[i], V0_i = pc.sys.volume.v[i];
    vec2 dx = vec2(0.0), dxw = vec2(0.0);
    FLUID_BEGIN(i, j, k)
        dx += (li * pc.sys.volume.v[j] + pc.sys.factor.v[j] * V0_i) * grad_k(xi - pc.P.v[j]);
    FLUID_END
    if (li != 0.0) {
        BOUNDARY_BEGIN(i, b, k)
            dxw += (li * pc.sys.bvol.v[b]) * grad_k(xi - pc.sys.bpos.v[b]);
        BOUNDARY_END
    }
    float w = 1.0 / pc.sys.mass.v[i];
    vec2 x = xi + w * (dx + dxw);
    vec2 unused = vec2(0.0);
    clamp_to_fluid(i, x, unused, false);
    pc.Q.v[i] = x;
    pc.sys.dv_wall.v[i] += (w / pc.dt) * dxw;
    check_finite(x.x + x.y);
}
