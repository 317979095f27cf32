#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 2: lap p = div with Neumann walls, p = (sum - h^2 div) / 4;
// one Jacobi iteration (parity 2) or a red-black half-sweep in place (parity 0, 1; only that
// colour is launched, grid.glsl sweep_cell).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats p_out;
    Floats p_in;
    Floats div;
    uint parity;
    // grid.pressure_tolerance: 0 off; 1 skip the sweep once control[0] (converged) is set; 2 the
    // same but copy p_in to p_out (the last Jacobi sweep of an odd cap: checks fall after an
    // even count, so the converged iterate must reach the buffer the cap's count ends in)
    uint stop;
    Uints control;   // pressure_residual.comp's
    Uints flags;     // per cell: bit 0 solid, bits 1-4 W, E, S, N neighbour solid (grid.glsl)
} pc;
#include "grid.glsl"

void main() {
    bool skip = pc.stop != 0u && pc.control.v[0] != 0u;
    if (skip && pc.stop == 1u) return;
    ivec2 ij;
    if (!sweep_cell(pc.parity, ij)) return;
    if (skip) {
        int c = idx(ij);
        pc.p_out.v[c] = pc.p_in.v[c];
        return;
    }
    int c = idx(ij);
    uint f = pc.flags.v[c];
    if ((f & 1u) != 0u) return;
    float value = (neighbour_sum_flags(pc.p_in, 0, c, KIND_SCALAR, f) - pc.h * pc.h * pc.div.v[c]) * 0.25;
    pc.p_out.v[c] = value;
    check_finite(value);
}
