#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Stam's advect: semi-Lagrangian back-trace through (u, v), bilinear interpolation over
// the fluid taps (solid taps dropped, weights renormalised), every plane of a group (`map`:
// common.glsl group_plane, the same in dst and src).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint PLANES = 1u;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dst;
    Floats src;
    Floats velocity;   // (u, v) planes that trace the cells back
    float dt;
    uint map;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    vec2 back = vec2(ij) - pc.dt * vec2(pc.velocity.v[c], pc.velocity.v[cells() + c]) / pc.h;
    back = clamp(back, vec2(0.5), vec2(pc.W, pc.H) + 0.5);
    ivec2 i0 = ivec2(floor(back));
    vec2 f = back - vec2(i0);
    int c00 = idx(i0), c10 = c00 + 1, c01 = c00 + stride(), c11 = c01 + 1;
    float w00 = is_solid(c00) ? 0.0 : (1.0 - f.x) * (1.0 - f.y);
    float w10 = is_solid(c10) ? 0.0 : f.x * (1.0 - f.y);
    float w01 = is_solid(c01) ? 0.0 : (1.0 - f.x) * f.y;
    float w11 = is_solid(c11) ? 0.0 : f.x * f.y;
    float wsum = w00 + w10 + w01 + w11;
    [[unroll]] for (uint p = 0u; p < PLANES; ++p) {
        int b = group_plane(pc.map, p) * cells();
        float value = pc.src.v[b + c];
        if (wsum >= 1e-6)
            value = (w00 * pc.src.v[b + c00] + w10 * pc.src.v[b + c10] + w01 * pc.src.v[b + c01] +
                     w11 * pc.src.v[b + c11]) / wsum;
        pc.dst.v[b + c] = value;
        check_finite(value);
    }
}
