#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The end of a dfsph or pbf substep ("filter_velocity"): XSPH (Monaghan 1989; Macklin &
// Müller 2013 eq. 17) on the substep's velocities,
//   v_i' = v_i + c sum_j V0_j / theta_j (v_j - v_i) W_ij,
// then (extra = 1, dfsph) Coulomb friction against the boundary's pressure impulse dv_wall of
// the substep (pbf applies it in update_velocity). Writes v' to aux (the host copies it to
// vel: the sum reads the neighbours' v) and the exported acceleration (v' - v_start) / dt.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid loop's columns as texel buffers (sph_solver.glsl FLUID_TEXELS_BEGIN): 0 the lists,
// 1 V0, 2 theta, 3 the positions, 4 the velocities.
#define SPH_TEXELS
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_volume;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer t_theta;
layout(set = 0, binding = 3, VEC2_TEXELS) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 4, VEC2_TEXELS) uniform readonly imageBuffer t_vel;
#include "sph.glsl"
#include "sph_solver.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i], vi = pc.sys.vel.v[i];
    vec2 v = vi;
    if (pc.sys.xsph > 0.0) {
        vec2 sum = vec2(0.0);
        const SphKernel kc = kernel_constants();
        FLUID_TEXELS_BEGIN(i, j, k)
            sum += (imageLoad(t_volume, int(j)).r / imageLoad(t_theta, int(j)).r * W_k(length(xi - TEXEL_VEC2(t_pos, j)), kc)) *
                   (TEXEL_VEC2(t_vel, j) - vi);
        FLUID_END
        v += pc.sys.xsph * sum;
    }
    if (pc.extra == 1u) {
        vec2 vb = boundary_velocity(i, xi);
        vec2 vf = coulomb(v, pc.sys.dv_wall.v[i], vb);
        pc.sys.work.v[i] += pc.sys.mass.v[i] * dot(vf - v, vb);
        v = vf;
    }
    pc.sys.aux.v[i] = v;
    pc.sys.acc.v[i] = (v - pc.sys.acc.v[i]) / pc.dt;
    check_finite(v.x + v.y);
}
