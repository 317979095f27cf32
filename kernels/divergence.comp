#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 1: div = (u_E - u_W + v_N - v_S) / 2h, ghost values at walls (a solid
// neighbour's normal velocity is the cell's reflected: grid.glsl tap). The fields are storage
// texel buffers (pushed descriptors; pressure.comp says why), the solid tests the cell's flags word.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer div;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer velocity;   // (u, v) planes
// per cell: bit 0 solid, bits 1-4 W, E, S, N neighbour solid (grid.glsl)
layout(set = 0, binding = 2, r32ui) uniform readonly uimageBuffer flags;
layout(push_constant) uniform Push {
    GRID_HEADER
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    uint f = imageLoad(flags, c).r;
    if ((f & 1u) != 0u) return;
    int vb = cells();
    float uc = imageLoad(velocity, c).r, vc = imageLoad(velocity, vb + c).r;
    float ue = (f & 4u) != 0u ? -uc : imageLoad(velocity, c + 1).r;
    float uw = (f & 2u) != 0u ? -uc : imageLoad(velocity, c - 1).r;
    float vn = (f & 16u) != 0u ? -vc : imageLoad(velocity, vb + c + stride()).r;
    float vs = (f & 8u) != 0u ? -vc : imageLoad(velocity, vb + c - stride()).r;
    float value = ((ue - uw) + (vn - vs)) / (2.0 * pc.h);
    imageStore(div, c, vec4(value));
    check_finite(value);
}
