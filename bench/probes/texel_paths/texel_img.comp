#version 460
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer p_out;
layout(set = 0, binding = 1) uniform samplerBuffer p_in;
layout(set = 0, binding = 2) uniform samplerBuffer div;
layout(set = 0, binding = 3) uniform usamplerBuffer flags;
layout(push_constant) uniform P { int W; float h2; } pc;
void main() {
    ivec2 ij = ivec2(gl_GlobalInvocationID.xy) + 1;
    if (ij.x > pc.W || ij.y > pc.W) return;
    int s = pc.W + 2; int c = ij.x + s * ij.y;
    uint f = texelFetch(flags, c).r;
    if ((f & 1u) != 0u) return;
    float xc = texelFetch(p_in, c).r;
    float w = (f & 2u) != 0u ? xc : texelFetch(p_in, c - 1).r;
    float e = (f & 4u) != 0u ? xc : texelFetch(p_in, c + 1).r;
    float so = (f & 8u) != 0u ? xc : texelFetch(p_in, c - s).r;
    float n = (f & 16u) != 0u ? xc : texelFetch(p_in, c + s).r;
    imageStore(p_out, c, vec4((w + e + so + n - pc.h2 * texelFetch(div, c).r) * 0.25));
}
