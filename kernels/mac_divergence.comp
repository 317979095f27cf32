#version 460
#extension GL_GOOGLE_include_directive : require
// The MAC projection, part 1: the compact divergence of the face velocities,
// div = (u(i, j) - u(i-1, j) + v(i, j) - v(i, j-1)) / h; solid faces hold 0 (mac.glsl).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats velocity;   // u and v face planes
    Floats div;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    int vb = cells();
    float du = pc.velocity.v[c] - pc.velocity.v[c - 1];
    float dv = pc.velocity.v[vb + c] - pc.velocity.v[vb + c - stride()];
    float value = (du + dv) / pc.h;
    pc.div.v[c] = value;
    check_finite(value);
}
