#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// DFSPH: the velocity change of one iteration's dkappa (the consistent symmetric pressure
// force on the rest-volume density, docs/kernels.md; wall factor gamma = 1, Akinci 2012):
//   a_i = -(1/rho0_i) [ sum_j V0_j (dk_i + dk_j) gradW_ij + gamma dk_i sum_b V_b gradW_ib ],
//   v_i += dt a_i.
// The boundary part joins dv_wall (friction); against a moving boundary particle it does work
// m_i dt a_ib.v_b (monitor).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 V0, 2 dkappa, 3 the cached gradients.
#define SPH_TEXELS
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_dkappa;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_grad;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    float ki = pc.sys.dkappa.v[i];
    float rho0_i = rest_density(i);
    vec2 ap = vec2(0.0), aw = vec2(0.0);
    float work = 0.0;
    FLUID_TEXELS_BEGIN(i, j, k)
        ap += imageLoad(t_volume, int(j)).r * (ki + imageLoad(t_dkappa, int(j)).r) * TEXEL_VEC2(t_grad, k);
    FLUID_END
    if (ki != 0.0) {
        float m_i = pc.sys.mass.v[i];
        BOUNDARY_BEGIN(i, b, k)
            vec2 ab = -(pc.sys.wall_factor * ki * pc.sys.bvol.v[b] / rho0_i) * pc.sys.nbr_grad.v[k];
            aw += ab;
            work += m_i * pc.dt * dot(ab, pc.sys.bvel.v[b]);
        BOUNDARY_END
        pc.sys.dv_wall.v[i] += pc.dt * aw;
        pc.sys.work.v[i] += work;
    }
    vec2 v = pc.sys.vel.v[i] + pc.dt * (aw - ap / rho0_i);
    pc.sys.vel.v[i] = v;
    check_finite(v.x + v.y);
}
