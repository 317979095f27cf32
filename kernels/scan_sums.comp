#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Exclusive prefix sum, step 2 of 3: one workgroup scans the block totals in place
// (up to 4096 blocks, i.e. 4M values).
#include "common.glsl"
layout(local_size_x = 1024) in;
layout(push_constant) uniform Push { Uints src; Uints dst; Uints block_sums; uint n; } pc;
shared uint partial[1024];

void main() {
    uint t = gl_LocalInvocationID.x;
    uint v[4];
    uint sum = 0u;
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
        uint i = t * 4u + k;
        v[k] = i < pc.n ? pc.block_sums.v[i] : 0u;
        sum += v[k];
    }
    partial[t] = sum;
    barrier();
    for (uint offset = 1u; offset < 1024u; offset *= 2u) {
        uint add = t >= offset ? partial[t - offset] : 0u;
        barrier();
        partial[t] += add;
        barrier();
    }
    uint running = partial[t] - sum;
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
        uint i = t * 4u + k;
        if (i < pc.n) pc.block_sums.v[i] = running;
        running += v[k];
    }
}
