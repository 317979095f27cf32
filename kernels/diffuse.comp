#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Stam's diffuse: implicit (I - k dt lap) x = x0, one Jacobi iteration (parity 2) or one
// red-black Gauss-Seidel half-sweep in place (parity 0 or 1, x_out == x_in; only that colour
// is launched, grid.glsl sweep_cell), on every
// plane of a field. Per plane c = 1/a with a = k dt / h^2:  x = (c x0 + sum) / (c + 4),
// which is Stam's (x0 + a sum) / (1 + 4a); c < 0 marks a plane that does not diffuse.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint PLANES = 1u;
layout(constant_id = 3) const uint KINDS = 0u;   // 2 bits per plane: KIND_SCALAR, KIND_U, KIND_V
// 1: `flags` holds one plane per field plane (the MAC faces' flags, GridFluid::face_flags_;
// docs/kernels.md "MAC layout"), 0: one plane for the field (the cells').
layout(constant_id = 4) const uint FACE_FLAGS = 0u;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats x_out;
    Floats x_in;
    Floats x0;
    uint parity;    // 0 or 1: red-black half-sweep over cells with (i+j)%2 == parity; 2: Jacobi
    uint unused;
    float c[8];
    Uints flags;    // per cell: bit 0 solid, bits 1-4 W, E, S, N neighbour solid (grid.glsl)
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij;
    if (!sweep_cell(pc.parity, ij)) return;
    int cell = idx(ij);
    uint f = FACE_FLAGS != 0u ? 0u : pc.flags.v[cell];
    if ((f & 1u) != 0u) return;
    [[unroll]] for (uint p = 0u; p < PLANES; ++p) {
        int base = int(p) * cells();
        if (FACE_FLAGS != 0u) {
            f = pc.flags.v[base + cell];
            if ((f & 1u) != 0u) continue;   // a solid face keeps its 0
        }
        float cp = pc.c[p];
        float x0 = pc.x0.v[base + cell];
        float value = cp < 0.0 ? x0
                               : (cp * x0 + neighbour_sum_flags(pc.x_in, base, cell, (KINDS >> (2u * p)) & 3u, f)) /
                                     (cp + 4.0);
        pc.x_out.v[base + cell] = value;
        check_finite(value);
    }
}
