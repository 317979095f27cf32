#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Exclusive prefix sum, step 1 of 3: each workgroup scans 1024 values (4 per thread) and
// writes its total to block_sums.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push { Uints src; Uints dst; Uints block_sums; uint n; } pc;
shared uint partial[256];

void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = gl_WorkGroupID.x * 1024u + t * 4u;
    uint v[4];
    uint sum = 0u;
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
        v[k] = base + k < pc.n ? pc.src.v[base + k] : 0u;
        sum += v[k];
    }
    partial[t] = sum;
    barrier();
    // Hillis-Steele inclusive scan of the 256 thread totals.
    for (uint offset = 1u; offset < 256u; offset *= 2u) {
        uint add = t >= offset ? partial[t - offset] : 0u;
        barrier();
        partial[t] += add;
        barrier();
    }
    uint running = partial[t] - sum;   // exclusive
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
        if (base + k < pc.n) pc.dst.v[base + k] = running;
        running += v[k];
    }
    if (t == 255u) pc.block_sums.v[gl_WorkGroupID.x] = partial[255];
}
