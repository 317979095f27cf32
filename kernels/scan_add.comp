#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Exclusive prefix sum, step 3 of 3: adds each block's offset to its values.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push { Uints src; Uints dst; Uints block_sums; uint n; } pc;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.n) return;
    pc.dst.v[i] += pc.block_sums.v[i / 1024u];
}
