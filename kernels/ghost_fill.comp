#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The boundary rule's ghosts for the sharper advection schemes (docs/kernels.md "Advection near
// solids"). `list` holds, two words each, a storage index and the neighbours a ghost there reads:
// kept edge neighbours in bits 0-3 (-x, +x, -y, +y), kept diagonal neighbours in bits 4-7
// ((-1,-1), (+1,-1), (-1,+1), (+1,+1)), built once on the host (grid_fluid.cpp ghost_list):
//   per_entry 0: every solid cell with a fluid neighbour (a cell field: the collocated velocity,
//     any dye), the same entry for every plane of the group;
//   per_entry 1: the MAC velocity's faces inside the solids with a kept neighbour face, the
//     face's plane (0 u, 1 v) in bits 8-11 of the second word.
//   mode 0 (fill): the solid cell of each plane of buffer a gets the mean over its fluid edge
//     neighbours, the velocity component normal to the shared face reflected (-u across an x
//     face, -v across a y face), scalars copied; with none, the mean over its fluid diagonal
//     neighbours reflected across both faces. It reads fluid cells and writes solid ones only.
//   mode 1 (clear): the listed cells of every plane of buffers a, b, c (those `buffers` names)
//     get 0 again, so that no field holds a ghost outside the stages that read it.
// A plane's kind (KIND_SCALAR, KIND_U, KIND_V) is 2 bits of `kinds` per plane of the group.
#include "common.glsl"
layout(local_size_x = 64) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats a;
    Floats b;
    Floats c;
    Uints list;
    uint count;
    uint kinds;     // 2 bits per plane of the group (fill)
    uint mode;      // 0 fill a, 1 clear
    uint buffers;   // clear: bit k set when buffer k (a, b, c) is cleared
    uint map_a, map_b, map_c;   // each buffer's plane map (common.glsl group_plane)
    uint planes;
    uint per_entry;   // 1: each entry names its plane
} pc;
#include "grid.glsl"

float ghost(int base, int cell, uint edges, uint diagonal, uint kind) {
    float sx = kind == KIND_U ? -1.0 : 1.0, sy = kind == KIND_V ? -1.0 : 1.0;
    int s = stride();
    float sum = 0.0;
    if (edges != 0u) {
        if ((edges & 1u) != 0u) sum += sx * pc.a.v[base + cell - 1];
        if ((edges & 2u) != 0u) sum += sx * pc.a.v[base + cell + 1];
        if ((edges & 4u) != 0u) sum += sy * pc.a.v[base + cell - s];
        if ((edges & 8u) != 0u) sum += sy * pc.a.v[base + cell + s];
        return sum / float(bitCount(edges));
    }
    float sxy = sx * sy;
    if ((diagonal & 1u) != 0u) sum += sxy * pc.a.v[base + cell - s - 1];
    if ((diagonal & 2u) != 0u) sum += sxy * pc.a.v[base + cell - s + 1];
    if ((diagonal & 4u) != 0u) sum += sxy * pc.a.v[base + cell + s - 1];
    if ((diagonal & 8u) != 0u) sum += sxy * pc.a.v[base + cell + s + 1];
    return diagonal != 0u ? sum / float(bitCount(diagonal)) : 0.0;
}

void main() {
    uint e = gl_GlobalInvocationID.x;
    if (e >= pc.count) return;
    int cell = int(pc.list.v[2u * e]);
    uint masks = pc.list.v[2u * e + 1u];
    int n = cells();
    uint first = pc.per_entry != 0u ? (masks >> 8) & 15u : 0u;
    uint last = pc.per_entry != 0u ? first + 1u : pc.planes;
    for (uint p = first; p < last; ++p) {
        if (pc.mode == 0u) {
            int base = group_plane(pc.map_a, p) * n;
            pc.a.v[base + cell] = ghost(base, cell, masks & 15u, (masks >> 4) & 15u, (pc.kinds >> (2u * p)) & 3u);
        } else {
            if ((pc.buffers & 1u) != 0u) pc.a.v[group_plane(pc.map_a, p) * n + cell] = 0.0;
            if ((pc.buffers & 2u) != 0u) pc.b.v[group_plane(pc.map_b, p) * n + cell] = 0.0;
            if ((pc.buffers & 4u) != 0u) pc.c.v[group_plane(pc.map_c, p) * n + cell] = 0.0;
        }
    }
}
