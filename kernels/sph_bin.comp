#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Neighbour grid, step 1: each live particle's cell (cell size h) and the count per cell.
// extra = 1: the same for the boundary particles (their own grid: bpos, bcell, bcell_count).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    if (pc.extra == 1u) {
        uint c = cell_index(cell_of(pc.sys.bpos.v[i]));
        pc.sys.bcell.v[i] = c;
        atomicAdd(pc.sys.bcell_count.v[c], 1u);
        return;
    }
    if (pc.sys.mass.v[i] <= 0.0) {
        pc.sys.cell.v[i] = 0xffffffffu;
        return;
    }
    uint c = cell_index(cell_of(pc.sys.pos.v[i]));
    pc.sys.cell.v[i] = c;
    atomicAdd(pc.sys.cell_count.v[c], 1u);
}
