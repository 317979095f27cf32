#version 460
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_scalar_block_layout : require
layout(local_size_x = 16, local_size_y = 16) in;
layout(buffer_reference, scalar) buffer Floats { float v[]; };
layout(buffer_reference, scalar) buffer Uints { uint v[]; };
layout(push_constant) uniform P { Floats p_out; Floats p_in; Floats div; Uints flags; int W; float h2; } pc;
void main() {
    ivec2 ij = ivec2(gl_GlobalInvocationID.xy) + 1;
    if (ij.x > pc.W || ij.y > pc.W) return;
    int s = pc.W + 2; int c = ij.x + s * ij.y;
    uint f = pc.flags.v[c];
    if ((f & 1u) != 0u) return;
    float xc = pc.p_in.v[c];
    float w = (f & 2u) != 0u ? xc : pc.p_in.v[c - 1];
    float e = (f & 4u) != 0u ? xc : pc.p_in.v[c + 1];
    float so = (f & 8u) != 0u ? xc : pc.p_in.v[c - s];
    float n = (f & 16u) != 0u ? xc : pc.p_in.v[c + s];
    pc.p_out.v[c] = (w + e + so + n - pc.h2 * pc.div.v[c]) * 0.25;
}
