#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Frame statistics, pass 2 of 2: one workgroup reduces the rows of `partials` column by
// column, into `result` (the frame's readback memory). Columns below `sums` are summed, the
// rest take the maximum. Invocation t folds rows t, t + 256, ... in order, then a fixed tree
// joins the 256: the same order on every run.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push {
    Status status;
    Floats partials;
    Floats result;   // one value per column
    uint rows;
    uint columns;
    uint sums;       // columns [0, sums) are sums, [sums, columns) maxima
    uint tag;
} pc;
#include "stats.glsl"

void main() {
    uint t = gl_LocalInvocationID.x;
    for (uint col = 0u; col < pc.columns; ++col) {
        bool sum = col < pc.sums;
        float acc = 0.0;
        for (uint r = t; r < pc.rows; r += 256u) {
            float v = pc.partials.v[r * pc.columns + col];
            acc = sum ? acc + v : max(acc, v);
        }
        float total = sum ? reduce_sum(acc) : reduce_max(acc);
        if (t == 0u) {
            pc.result.v[col] = total;
            if (isnan(total) || isinf(total)) {
                atomicMin(pc.status.first_tag, pc.tag);
                atomicAdd(pc.status.count, 1u);
            }
        }
    }
}
