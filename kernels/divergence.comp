#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 1: div = (u_E - u_W + v_N - v_S) / 2h, ghost values at walls.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats velocity;   // (u, v) planes
    Floats div;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    int vb = cells();
    float uc = pc.velocity.v[c], vc = pc.velocity.v[vb + c];
    float du = tap(pc.velocity, 0, c + 1, uc, KIND_U, true) - tap(pc.velocity, 0, c - 1, uc, KIND_U, true);
    float dv = tap(pc.velocity, vb, c + stride(), vc, KIND_V, false) -
               tap(pc.velocity, vb, c - stride(), vc, KIND_V, false);
    float value = (du + dv) / (2.0 * pc.h);
    pc.div.v[c] = value;
    check_finite(value);
}
