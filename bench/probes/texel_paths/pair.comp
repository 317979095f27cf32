// The engine's pressure_pairs sweep (kernels/pressure.comp with GRID_PAIRS) reduced to its arithmetic:
// invocation (g, y) owns the cells (2g, 2g + 1) of row y + 1, one rg32 texel.
#version 460
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0, rg32f) uniform imageBuffer p_out;
layout(set = 0, binding = 1, rg32f) uniform readonly imageBuffer t_in;
layout(set = 0, binding = 2, rg32f) uniform readonly imageBuffer div;
layout(set = 0, binding = 3, rg32ui) uniform readonly uimageBuffer flags;
layout(push_constant) uniform P { int W; float h2; uint parity; uint stop; uint check; } pc;
void main() {
    // one invocation: cells (2g, 2g+1) of row j, g = 0 .. S/2-1, S = W + 2 even
    int S = pc.W + 2, half_s = S / 2;
    int g = int(gl_GlobalInvocationID.x), j = int(gl_GlobalInvocationID.y) + 1;
    if (g >= half_s || j > pc.W) return;
    int k = g + half_s * j;
    uvec2 f = imageLoad(flags, k).rg;
    vec2 xc = imageLoad(t_in, k).rg;
    if (((f.x & f.y) & 1u) != 0u) return;
    float wl = imageLoad(t_in, k - 1).g, er = imageLoad(t_in, k + 1).r;
    vec2 so = imageLoad(t_in, k - half_s).rg, n = imageLoad(t_in, k + half_s).rg;
    vec2 d = imageLoad(div, k).rg;
    // cell a = 2g: west wl, east xc.y; cell b = 2g+1: west xc.x, east er
    float wa = (f.x & 2u) != 0u ? xc.x : wl, ea = (f.x & 4u) != 0u ? xc.x : xc.y;
    float sa = (f.x & 8u) != 0u ? xc.x : so.x, na = (f.x & 16u) != 0u ? xc.x : n.x;
    float wb = (f.y & 2u) != 0u ? xc.y : xc.x, eb = (f.y & 4u) != 0u ? xc.y : er;
    float sb = (f.y & 8u) != 0u ? xc.y : so.y, nb = (f.y & 16u) != 0u ? xc.y : n.y;
    float va = ((wa + ea + sa + na) - pc.h2 * d.x) * 0.25;
    float vb = ((wb + eb + sb + nb) - pc.h2 * d.y) * 0.25;
    vec2 old = imageLoad(p_out, k).rg; vec2 v = vec2((f.x & 1u) != 0u ? old.x : va, (f.y & 1u) != 0u ? old.y : vb);
    imageStore(p_out, k, vec4(v, 0.0, 0.0));
}
