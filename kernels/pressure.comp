#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 2: lap p = div with Neumann walls, p = (sum - h^2 div) / 4;
// one Jacobi iteration (parity 2) or a red-black half-sweep in place (parity 0, 1).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats p_out;
    Floats p_in;
    Floats div;
    uint parity;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    if (pc.parity < 2u && uint((ij.x + ij.y) & 1) != pc.parity) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    float value = (neighbour_sum(pc.p_in, 0, c, KIND_SCALAR) - pc.h * pc.h * pc.div.v[c]) * 0.25;
    pc.p_out.v[c] = value;
    check_finite(value);
}
