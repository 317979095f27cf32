#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Takes dye from a box of cells for the host (a sponge soaking up smoke): up to `up_to` of one
// layer, from every fluid cell of the box in proportion to what it holds, so the region keeps
// its shape and never goes negative. One workgroup: it sums the region (fixed order: the
// result is the same on every run), scales it, and reports what it removed — the sum of the
// cells' decrements, exactly what left the grid.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;        // the dye field
    Floats report;     // [0]: what was taken
    ivec2 lo, hi;      // the box, inclusive cells
    float up_to;
    int layer;
} pc;
#include "grid.glsl"

shared float partial[256];

float reduce(float value) {
    uint t = gl_LocalInvocationID.x;
    partial[t] = value;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) {
        if (t < s) partial[t] += partial[t + s];
        barrier();
    }
    float total = partial[0];
    barrier();
    return total;
}

void main() {
    uint t = gl_LocalInvocationID.x;
    ivec2 size = pc.hi - pc.lo + 1;
    int n = size.x * size.y;
    int base = pc.layer * cells();
    float held = 0.0;
    for (int k = int(t); k < n; k += 256) {
        int c = idx(pc.lo + ivec2(k % size.x, k / size.x));
        if (!is_solid(c)) held += max(pc.dye.v[base + c], 0.0);
    }
    float total = reduce(held);
    float f = total > 0.0 ? min(1.0, pc.up_to / total) : 0.0;
    float removed = 0.0;
    for (int k = int(t); k < n; k += 256) {
        int c = idx(pc.lo + ivec2(k % size.x, k / size.x));
        if (is_solid(c)) continue;
        float before = pc.dye.v[base + c];
        float after = before > 0.0 ? before - f * before : before;
        pc.dye.v[base + c] = after;
        removed += before - after;
    }
    float taken = reduce(removed);
    if (t == 0u) {
        pc.report.v[0] = taken;
        check_finite(taken);
    }
}
