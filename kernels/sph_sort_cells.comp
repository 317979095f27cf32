#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Neighbour grid, step 4: sorts each cell's indices ascending (insertion sort; a cell holds
// a handful), so that the scatter's arbitrary atomic order never reaches a sum: determinism.
// extra = 1: the boundary particles' grid.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint c = gl_GlobalInvocationID.x;
    if (c >= uint(pc.sys.cells.x * pc.sys.cells.y)) return;
    Uints start = pc.extra == 1u ? pc.sys.bcell_start : pc.sys.cell_start;
    Uints count = pc.extra == 1u ? pc.sys.bcell_count : pc.sys.cell_count;
    Uints sorted = pc.extra == 1u ? pc.sys.bsorted : pc.sys.sorted;
    uint s = start.v[c], e = s + count.v[c];
    for (uint a = s + 1u; a < e; ++a) {
        uint key = sorted.v[a];
        uint b = a;
        while (b > s && sorted.v[b - 1u] > key) {
            sorted.v[b] = sorted.v[b - 1u];
            --b;
        }
        sorted.v[b] = key;
    }
}
