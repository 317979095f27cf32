#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Neighbour grid, step 3: each live particle's index into its cell's range of 'sorted'.
// extra = 1: the boundary particles' grid.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    if (pc.extra == 1u) {
        uint c = pc.sys.bcell.v[i];
        pc.sys.bsorted.v[pc.sys.bcell_start.v[c] + atomicAdd(pc.sys.bcursor.v[c], 1u)] = i;
        return;
    }
    uint c = pc.sys.cell.v[i];
    if (c == 0xffffffffu) return;
    pc.sys.sorted.v[pc.sys.cell_start.v[c] + atomicAdd(pc.sys.cursor.v[c], 1u)] = i;
}
