#version 460
#extension GL_GOOGLE_include_directive : require
// The MAC projection, part 3: each fluid face loses the compact pressure difference across it,
// u(i, j) -= (p(i+1, j) - p(i, j)) / h, v(i, j) -= (p(i, j+1) - p(i, j)) / h. The invocation of
// cell (i, j) owns its east and north faces; solid faces keep their 0. With part 2 (pressure.comp:
// the 5-point Laplacian, Neumann at solid cells) the new divergence is the solve's residual.
// A projection by increments (grid.pressure_refinements) passes each round's correction as p and
// the pressure as acc, which gains the correction.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats velocity;   // u and v face planes, updated in place
    Floats p;
    Floats acc;        // accumulate 1 (grid.pressure_refinements): acc += p at each fluid cell
    uint accumulate;
    uint pad;
} pc;
#include "grid.glsl"
#include "mac.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    float p0 = pc.p.v[c];
    if (pc.accumulate != 0u) pc.acc.v[c] += p0;   // the cell's own word: no other invocation reads it
    if (!is_solid(c + 1)) {
        float u = pc.velocity.v[c] - (pc.p.v[c + 1] - p0) / pc.h;
        pc.velocity.v[c] = u;
        check_finite(u);
    }
    if (!is_solid(c + stride())) {
        int k = cells() + c;
        float v = pc.velocity.v[k] - (pc.p.v[c + stride()] - p0) / pc.h;
        pc.velocity.v[k] = v;
        check_finite(v);
    }
}
