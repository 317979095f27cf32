#version 460
#extension GL_EXT_buffer_reference : require
layout(local_size_x = 16, local_size_y = 16) in;
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Uints { uint v[]; };
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer p_out;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_in;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer div;
layout(set = 0, binding = 3, r32ui) uniform readonly uimageBuffer flags;
layout(push_constant) uniform P { int W; float h2; uint parity; uint stop; uint check; } pc;
int stride() { return pc.W + 2; }
int idx(ivec2 ij) { return ij.x + stride() * ij.y; }
bool interior_cell(out ivec2 ij) {
    ij = ivec2(gl_GlobalInvocationID.xy) + ivec2(1);
    return ij.x <= pc.W && ij.y <= pc.W;
}
bool sweep_cell(uint parity, out ivec2 ij) {
    if (parity >= 2u) return interior_cell(ij);
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ij = ivec2(2 * g.x + 1 + ((g.y + 2 + int(parity)) & 1), g.y + 1);
    return ij.x <= pc.W && ij.y <= pc.W;
}
void main() {
    bool skip = pc.stop != 0u;
    if (skip && pc.stop == 1u) return;
    ivec2 ij;
    if (!sweep_cell(pc.parity, ij)) return;
    int c = idx(ij);
    if (skip) { imageStore(p_out, c, imageLoad(t_in, c)); return; }
    uint f = imageLoad(flags, c).r;
    if ((f & 1u) != 0u) return;
    float xc = imageLoad(t_in, c).r;
    float w = (f & 2u) != 0u ? xc : imageLoad(t_in, c - 1).r;
    float e = (f & 4u) != 0u ? xc : imageLoad(t_in, c + 1).r;
    float so = (f & 8u) != 0u ? xc : imageLoad(t_in, c - stride()).r;
    float n = (f & 16u) != 0u ? xc : imageLoad(t_in, c + stride()).r;
    float value = ((w + e + so + n) - pc.h2 * imageLoad(div, c).r) * 0.25;
    imageStore(p_out, c, vec4(value));
}
