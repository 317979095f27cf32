#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Neighbour grid, step 4: sorts each cell's indices ascending (insertion sort; a cell holds
// a handful), so that the scatter's arbitrary atomic order never reaches a sum: determinism.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint c = gl_GlobalInvocationID.x;
    if (c >= uint(pc.sys.cells.x * pc.sys.cells.y)) return;
    uint s = pc.sys.cell_start.v[c], e = s + pc.sys.cell_count.v[c];
    for (uint a = s + 1u; a < e; ++a) {
        uint key = pc.sys.sorted.v[a];
        uint b = a;
        while (b > s && pc.sys.sorted.v[b - 1u] > key) {
            pc.sys.sorted.v[b] = pc.sys.sorted.v[b - 1u];
            --b;
        }
        pc.sys.sorted.v[b] = key;
    }
}
