#version 460
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) buffer O { float v[]; } p_out;
layout(set = 0, binding = 1) readonly buffer I { float v[]; } p_in;
layout(set = 0, binding = 2) readonly buffer D { float v[]; } div;
layout(set = 0, binding = 3) readonly buffer F { uint v[]; } flags;
layout(push_constant) uniform P { int W; float h2; } pc;
void main() {
    ivec2 ij = ivec2(gl_GlobalInvocationID.xy) + 1;
    if (ij.x > pc.W || ij.y > pc.W) return;
    int s = pc.W + 2; int c = ij.x + s * ij.y;
    uint f = flags.v[c];
    if ((f & 1u) != 0u) return;
    float xc = p_in.v[c];
    float w = (f & 2u) != 0u ? xc : p_in.v[c - 1];
    float e = (f & 4u) != 0u ? xc : p_in.v[c + 1];
    float so = (f & 8u) != 0u ? xc : p_in.v[c - s];
    float n = (f & 16u) != 0u ? xc : p_in.v[c + s];
    p_out.v[c] = (w + e + so + n - pc.h2 * div.v[c]) * 0.25;
}
