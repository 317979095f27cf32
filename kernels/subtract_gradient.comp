#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 3: (u, v) -= grad p, central differences, Neumann ghosts for p (a solid
// neighbour stands in with the cell's own pressure). The fields are storage texel buffers
// (pushed descriptors; pressure.comp says why), the solid tests the cell's flags word.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 0, r32f) uniform imageBuffer velocity;   // (u, v) planes, updated in place
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer p;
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
    float pc_ = imageLoad(p, c).r;
    float pe = (f & 4u) != 0u ? pc_ : imageLoad(p, c + 1).r, pw = (f & 2u) != 0u ? pc_ : imageLoad(p, c - 1).r;
    float pn = (f & 16u) != 0u ? pc_ : imageLoad(p, c + stride()).r;
    float ps = (f & 8u) != 0u ? pc_ : imageLoad(p, c - stride()).r;
    float gx = pe - pw, gy = pn - ps;
    float u = imageLoad(velocity, c).r - gx / (2.0 * pc.h);
    float v = imageLoad(velocity, cells() + c).r - gy / (2.0 * pc.h);
    imageStore(velocity, c, vec4(u));
    imageStore(velocity, cells() + c, vec4(v));
    check_finite(u + v);
}
