#version 460
#extension GL_GOOGLE_include_directive : require
// grid.pressure_tolerance's stop (docs/kernels.md "Residual stop"), two passes:
//   mode 0  every 16x16 workgroup sums, over its fluid cells, r'^2 and b'^2 with
//           r' = h^2 div - (sum - 4 p) (Stam's Laplacian, Neumann ghosts: a solid neighbour
//           reads p_c) and b' = h^2 div, into partials[2 g], partials[2 g + 1]
//   mode 1  one workgroup of 256 adds the partials in a fixed order; when
//           sqrt(sum r'^2 / sum b'^2) <= pc.tolerance it sets control[0] = 1 (converged) and
//           control[1] = pc.iteration (the sweeps or cycles the solve used)
// Both skip all work once control[0] is set: every later dispatch of that solve reads the
// flag and returns (no host round trip; the command buffer is fixed, the work is skipped).
// On convergence mode 1 also zeroes the solve's table of workgroup counts (grid/stoppable.hpp),
// so the solve's later dispatches, indirect through it, launch no workgroup.
// control: [0] converged, [1] iterations used, [2] the last check's ratio (float bits), [3] checks.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats p;
    Floats div;
    Floats partials;
    Uints control;
    uint mode;
    uint groups;       // mode 1: workgroups of mode 0
    float tolerance;
    uint iteration;
    Uints table;
    uint table_words;
    uint pad;
} pc;
#include "grid.glsl"

shared float rr[256];
shared float bb[256];

// Fixed-tree sum of the workgroup's (rr, bb) into element 0; n a power of two <= 256.
void reduce(uint t, uint n) {
    barrier();
    for (uint s = n / 2u; s > 0u; s >>= 1u) {
        if (t < s) {
            rr[t] += rr[t + s];
            bb[t] += bb[t + s];
        }
        barrier();
    }
}

void main() {
    if (pc.control.v[0] != 0u) return;   // uniform: the whole dispatch returns
    uint t = gl_LocalInvocationIndex;
    uint n = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
    if (pc.mode == 0u) {
        float r2 = 0.0, b2 = 0.0;
        ivec2 ij;
        if (interior_cell(ij)) {
            int c = idx(ij);
            if (!is_solid(c)) {
                float b = pc.h * pc.h * pc.div.v[c];
                float r = b - (neighbour_sum(pc.p, 0, c, KIND_SCALAR) - 4.0 * pc.p.v[c]);
                r2 = r * r;
                b2 = b * b;
            }
        }
        rr[t] = r2;
        bb[t] = b2;
        reduce(t, n);
        if (t == 0u) {
            uint g = gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y;
            pc.partials.v[2u * g] = rr[0];
            pc.partials.v[2u * g + 1u] = bb[0];
        }
        return;
    }
    float r2 = 0.0, b2 = 0.0;
    for (uint g = t; g < pc.groups; g += n) {
        r2 += pc.partials.v[2u * g];
        b2 += pc.partials.v[2u * g + 1u];
    }
    rr[t] = r2;
    bb[t] = b2;
    reduce(t, n);
    if (t == 0u) {
        // A non-finite sum gives a non-finite ratio: reported here and never "converged" (the
        // sweeps test for non-finite values on the solve's last sweep only, which a stop skips).
        float ratio = bb[0] == 0.0 ? 0.0 : sqrt(rr[0] / bb[0]);
        check_finite(ratio);
        pc.control.v[2] = floatBitsToUint(ratio);
        pc.control.v[3] += 1u;
        if (ratio <= pc.tolerance) {
            pc.control.v[1] = pc.iteration;
            pc.control.v[0] = 1u;
            for (uint w = 0u; w < pc.table_words; ++w) pc.table.v[w] = 0u;
        }
    }
}
