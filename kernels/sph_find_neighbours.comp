#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Neighbour lists, built once per substep and read by every later pass of it: for each live
// particle, the fluid particles j != i with r < h (in the neighbour loop's order: cells row by
// row, indices ascending), then the boundary particles with r < h. A particle with more than
// max_nbr of them is flagged (the list would drop neighbours): reported as a blow-up.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
// The fluid search's columns as texel buffers (docs/architecture.md "Kernels on llvmpipe"):
// 0 the lists (written), 1 the particles sorted by cell, 2 the cells' first entries, 3 their
// counts, 4 the positions (two r32f texels a particle); 5-8 the same of the boundary particles.
layout(set = 0, binding = 0, r32ui) uniform writeonly uimageBuffer t_nbr;
layout(set = 0, binding = 1, r32ui) uniform readonly uimageBuffer t_sorted;
layout(set = 0, binding = 2, r32ui) uniform readonly uimageBuffer t_cell_start;
layout(set = 0, binding = 3, r32ui) uniform readonly uimageBuffer t_cell_count;
layout(set = 0, binding = 4, VEC2_TEXELS) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 5, r32ui) uniform readonly uimageBuffer t_bcell_start;
layout(set = 0, binding = 6, r32ui) uniform readonly uimageBuffer t_bcell_count;
layout(set = 0, binding = 7, r32ui) uniform readonly uimageBuffer t_bsorted;
layout(set = 0, binding = 8, VEC2_TEXELS) uniform readonly imageBuffer t_bpos;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    if (pc.sys.mass.v[i] <= 0.0) {
        pc.sys.nbr_count.v[i] = 0u;
        return;
    }
    vec2 xi = pc.sys.pos.v[i];
    float h2 = pc.sys.h2;
    uint base = i * pc.sys.max_nbr, cap = pc.sys.max_nbr;
    uint n = 0u, wanted = 0u;
    // sph.glsl NEIGHBOURS_BEGIN's visit (the same cells, the same order) on the texel buffers.
    ivec2 c0 = cell_of(xi);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 c = c0 + ivec2(dx, dy);
            if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, pc.sys.cells))) continue;
            int ci = int(cell_index(c));
            uint s = imageLoad(t_cell_start, ci).r, e = s + imageLoad(t_cell_count, ci).r;
            for (uint k = s; k < e; ++k) {
                uint j = imageLoad(t_sorted, int(k)).r;
                vec2 d = xi - TEXEL_VEC2(t_pos, j);
                if (j != i && dot(d, d) < h2) {
                    if (n < cap) imageStore(t_nbr, int(base + n++), uvec4(j));
                    ++wanted;
                }
            }
        }
    uint nf = n;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 c = c0 + ivec2(dx, dy);
            if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, pc.sys.cells))) continue;
            int ci = int(cell_index(c));
            uint s = imageLoad(t_bcell_start, ci).r, e = s + imageLoad(t_bcell_count, ci).r;
            for (uint k = s; k < e; ++k) {
                uint b = imageLoad(t_bsorted, int(k)).r;
                vec2 d = xi - TEXEL_VEC2(t_bpos, b);
                if (dot(d, d) < h2) {
                    if (n < cap) imageStore(t_nbr, int(base + n++), uvec4(b));
                    ++wanted;
                }
            }
        }
    pc.sys.nbr_count.v[i] = nf | (n << 16);
    if (wanted > cap) {
        uint first = atomicMin(pc.status.overflow_tag, pc.tag);
        if (first >= pc.tag) atomicAdd(pc.status.overflow_count, 1u);
    }
}
