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
// The columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists, 1 V0,
// 2 dkappa, 3 the cached gradients, and the particle's own 4 mass, 5 velocity, 6 dv_wall,
// 7 work (read and written).
#define SPH_TEXELS
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_dkappa;
layout(set = 0, binding = 3, VEC2_TEXELS) uniform readonly imageBuffer t_grad;
layout(set = 0, binding = 4, r32f) uniform readonly imageBuffer t_mass;
layout(set = 0, binding = 5, VEC2_TEXELS) uniform imageBuffer t_vel;
layout(set = 0, binding = 6, VEC2_TEXELS) uniform imageBuffer t_dv_wall;
layout(set = 0, binding = 7, r32f) uniform imageBuffer t_work;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    float m_i = imageLoad(t_mass, int(i)).r;
    if (m_i <= 0.0) return;
    float ki = imageLoad(t_dkappa, int(i)).r;
    float rho0_i = rest_density(i);
    vec2 ap = vec2(0.0), aw = vec2(0.0);
    float work = 0.0;
    FLUID_TEXELS_BEGIN(i, j, k)
        ap += imageLoad(t_volume, int(j)).r * (ki + imageLoad(t_dkappa, int(j)).r) * TEXEL_VEC2(t_grad, k);
    FLUID_END
    if (ki != 0.0) {
        BOUNDARY_TEXELS_BEGIN(i, b, k)
            vec2 ab = -(pc.sys.wall_factor * ki * pc.sys.bvol.v[b] / rho0_i) * TEXEL_VEC2(t_grad, k);
            aw += ab;
            work += m_i * pc.dt * dot(ab, pc.sys.bvel.v[b]);
        BOUNDARY_END
        vec2 dvw = TEXEL_VEC2(t_dv_wall, i) + pc.dt * aw;
        STORE_VEC2(t_dv_wall, i, dvw);
        imageStore(t_work, int(i), vec4(imageLoad(t_work, int(i)).r + work));
    }
    vec2 v = TEXEL_VEC2(t_vel, i) + pc.dt * (aw - ap / rho0_i);
    STORE_VEC2(t_vel, i, v);
    check_finite(v.x + v.y);
}
