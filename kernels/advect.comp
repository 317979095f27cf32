#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Stam's advect: semi-Lagrangian back-trace through (u, v), bilinear interpolation over
// the fluid taps (solid taps dropped, weights renormalised), every plane of a group (`map`:
// common.glsl group_plane, the same in dst and src).
// The fields and the solid mask are storage texel buffers (pushed descriptors; pressure.comp
// says why).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint PLANES = 1u;
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer dst;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer src;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer velocity;   // (u, v) planes that trace the cells back
layout(set = 0, binding = 3, r32ui) uniform readonly uimageBuffer solid;    // per cell: 1 solid (GridFluid::solid_)
layout(push_constant) uniform Push {
    GRID_HEADER
    float dt;
    uint map;
} pc;
#include "grid.glsl"

bool solid_at(int c) { return imageLoad(solid, c).r != 0u; }

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (solid_at(c)) return;
    vec2 back = vec2(ij) - pc.dt * vec2(imageLoad(velocity, c).r, imageLoad(velocity, cells() + c).r) / pc.h;
    back = clamp(back, vec2(0.5), vec2(pc.W, pc.H) + 0.5);
    ivec2 i0 = ivec2(floor(back));
    vec2 f = back - vec2(i0);
    int c00 = idx(i0), c10 = c00 + 1, c01 = c00 + stride(), c11 = c01 + 1;
    float w00 = solid_at(c00) ? 0.0 : (1.0 - f.x) * (1.0 - f.y);
    float w10 = solid_at(c10) ? 0.0 : f.x * (1.0 - f.y);
    float w01 = solid_at(c01) ? 0.0 : (1.0 - f.x) * f.y;
    float w11 = solid_at(c11) ? 0.0 : f.x * f.y;
    float wsum = w00 + w10 + w01 + w11;
    [[unroll]] for (uint p = 0u; p < PLANES; ++p) {
        int b = group_plane(pc.map, p) * cells();
        float value = imageLoad(src, b + c).r;
        if (wsum >= 1e-6)
            value = (w00 * imageLoad(src, b + c00).r + w10 * imageLoad(src, b + c10).r +
                     w01 * imageLoad(src, b + c01).r + w11 * imageLoad(src, b + c11).r) / wsum;
        imageStore(dst, b + c, vec4(value));
        check_finite(value);
    }
}
