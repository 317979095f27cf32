#version 460
#extension GL_GOOGLE_include_directive : require
// Deposits dye from the host into a box of cells (a sponge wringing out smoke): `per_cell` of
// one layer into every fluid cell of the box (the host divides the amount by the box's fluid
// cells, so the total is the amount).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;
    ivec2 lo;          // first cell of the box
    ivec2 hi;          // last cell, inclusive
    float per_cell;
    int layer;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij = pc.lo + ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThan(ij, pc.hi))) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    int k = pc.layer * cells() + c;
    pc.dye.v[k] += pc.per_cell;
    check_finite(pc.dye.v[k]);
}
