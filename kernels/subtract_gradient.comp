#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 3: (u, v) -= grad p, central differences, Neumann ghosts for p.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats velocity;   // (u, v) planes, updated in place
    Floats p;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    float pc_ = pc.p.v[c];
    float gx = tap(pc.p, 0, c + 1, pc_, KIND_SCALAR, true) - tap(pc.p, 0, c - 1, pc_, KIND_SCALAR, true);
    float gy = tap(pc.p, 0, c + stride(), pc_, KIND_SCALAR, false) -
               tap(pc.p, 0, c - stride(), pc_, KIND_SCALAR, false);
    float u = pc.velocity.v[c] - gx / (2.0 * pc.h);
    float v = pc.velocity.v[cells() + c] - gy / (2.0 * pc.h);
    pc.velocity.v[c] = u;
    pc.velocity.v[cells() + c] = v;
    check_finite(u + v);
}
