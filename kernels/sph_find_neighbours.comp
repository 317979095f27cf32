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
    NEIGHBOURS_BEGIN(xi, j)
        vec2 d = xi - pc.sys.pos.v[j];
        if (j != i && dot(d, d) < h2) {
            if (n < cap) pc.sys.nbr.v[base + n++] = j;
            ++wanted;
        }
    NEIGHBOURS_END
    uint nf = n;
    ivec2 c0 = cell_of(xi);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 c = c0 + ivec2(dx, dy);
            if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, pc.sys.cells))) continue;
            uint ci = cell_index(c);
            uint s = pc.sys.bcell_start.v[ci], e = s + pc.sys.bcell_count.v[ci];
            for (uint k = s; k < e; ++k) {
                uint b = pc.sys.bsorted.v[k];
                vec2 d = xi - pc.sys.bpos.v[b];
                if (dot(d, d) < h2) {
                    if (n < cap) pc.sys.nbr.v[base + n++] = b;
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
