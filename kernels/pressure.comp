#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's project, part 2: lap p = div with Neumann walls, p = (sum - h^2 div) / 4;
// one Jacobi iteration (parity 2) or a red-black half-sweep in place (parity 0, 1; only that
// colour is launched, grid.glsl sweep_cell). The fields are storage texel buffers (pushed
// descriptors, gpu/kernel.hpp): llvmpipe loads a texel about twice as fast as a buffer word
// through an address (docs/architecture.md "Kernels on llvmpipe").
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
// Switches as specialization constants, not push-constant branches: llvmpipe runs both sides
// of a branch it cannot prove uniform, so the converged-copy path cost a load and a store per
// cell in every sweep (docs/architecture.md "Kernels on llvmpipe").
layout(constant_id = 2) const uint RED_BLACK = 0u;   // 1: a red-black half-sweep of colour pc.parity
// grid.pressure_tolerance: 0 off; 1 skip the sweep once control[0] (converged) is set; 2 the
// same but copy p_in to p_out (the last Jacobi sweep of an odd cap: checks fall after an
// even count, so the converged iterate must reach the buffer the cap's count ends in)
layout(constant_id = 3) const uint STOP = 0u;
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer p_out;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_in;    // p_in (== p_out in red-black)
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer div;
// per cell: bit 0 solid, bits 1-4 W, E, S, N neighbour solid (grid.glsl)
layout(set = 0, binding = 3, r32ui) uniform readonly uimageBuffer flags;
layout(push_constant) uniform Push {
    GRID_HEADER
    uint parity;     // red-black: the colour
    uint unused;
    Uints control;   // pressure_residual.comp's
    // 1: test the result for non-finite values (only the solve's last sweep: a non-finite value
    // never turns finite again in later sweeps, and the test costs ~25 % of a sweep on llvmpipe)
    uint check;
} pc;
#define GRID_TEXELS
#include "grid.glsl"

void main() {
    bool skip = STOP != 0u && pc.control.v[0] != 0u;
    if (STOP == 1u && skip) return;
    ivec2 ij;
    if (!sweep_cell(RED_BLACK != 0u ? pc.parity : 2u, ij)) return;
    int c = idx(ij);
    if (STOP == 2u && skip) {
        imageStore(p_out, c, imageLoad(t_in, c));
        return;
    }
    uint f = imageLoad(flags, c).r;
    if ((f & 1u) != 0u) return;
    float value = (texel_neighbour_sum(0, c, KIND_SCALAR, f) - pc.h * pc.h * imageLoad(div, c).r) * 0.25;
    imageStore(p_out, c, vec4(value));
    if (pc.check != 0u) check_finite(value);
}
