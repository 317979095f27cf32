#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Composites the dye layers into an RGBA8 image (row 0 at the top): each layer's colour
// weighted by its amount, opacity 1 - exp(-exposure * total), obstacles drawn with
// anti-aliased edges from the bilinear solid mask, sRGB-ish gamma. Transparent (style): the
// background has alpha 0 and the dye's opacity is the alpha; obstacles may be left out, or drawn
// alone (a separate layer).
#include "common.glsl"
#include "render.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint LAYERS = 1u;


layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;
    Uints image;
    RenderParams params;
    int out_w;
    int out_h;
    uint style;   // STYLE_* (render.glsl)
    uint pad;
} pc;
#include "grid.glsl"

float bilinear_solid(vec2 g) {
    ivec2 i0 = ivec2(floor(g));
    vec2 f = g - vec2(i0);
    int c = idx(i0);
    float s00 = float(is_solid(c)), s10 = float(is_solid(c + 1));
    float s01 = float(is_solid(c + stride())), s11 = float(is_solid(c + stride() + 1));
    return mix(mix(s00, s10, f.x), mix(s01, s11, f.x), f.y);
}

float bilinear(int base, vec2 g) {
    ivec2 i0 = ivec2(floor(g));
    vec2 f = g - vec2(i0);
    int c = base + idx(i0);
    return mix(mix(pc.dye.v[c], pc.dye.v[c + 1], f.x), mix(pc.dye.v[c + stride()], pc.dye.v[c + stride() + 1], f.x), f.y);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= pc.out_w || px.y >= pc.out_h) return;
    // Cell-centred grid coordinates: cell i has its centre at i.
    vec2 g = vec2((float(px.x) + 0.5) / float(pc.out_w) * float(pc.W) + 0.5,
                  (float(pc.out_h - px.y) - 0.5) / float(pc.out_h) * float(pc.H) + 0.5);
    vec2 gs = clamp(g, vec2(0.0), vec2(pc.W + 1, pc.H + 1) - 1e-3);
    vec2 gd = clamp(g, vec2(1.0), vec2(pc.W, pc.H) - 1e-3);
    vec3 colour = vec3(0.0);
    float total = 0.0;
    [[unroll]] for (uint k = 0u; k < LAYERS; ++k) {
        float d = max(bilinear(int(k) * cells(), gd), 0.0);
        colour += d * pc.params.colors[k].rgb;
        total += d;
    }
    bool content = (pc.style & STYLE_OBSTACLES_ONLY) == 0u;
    bool obstacles = (pc.style & STYLE_NO_OBSTACLES) == 0u;
    float opacity = content && total > 1e-6 ? 1.0 - exp(-pc.params.exposure * total) : 0.0;
    float solid = obstacles ? smoothstep(0.35, 0.65, bilinear_solid(gs)) : 0.0;
    uint pixel;
    if ((pc.style & STYLE_TRANSPARENT) == 0u) {
        vec3 rgb = pc.params.background.rgb;
        if (opacity > 0.0) rgb = mix(rgb, colour / total, opacity);
        rgb = mix(rgb, pc.params.obstacle.rgb, solid);
        pixel = packUnorm4x8(vec4(encode_gamma(rgb), 1.0));
    } else {
        vec3 premultiplied = vec3(0.0);
        float alpha = 0.0;
        if (opacity > 0.0) over(premultiplied, alpha, colour / total, opacity);
        over(premultiplied, alpha, pc.params.obstacle.rgb, solid);
        pixel = pack_straight(premultiplied, alpha);
    }
    pc.image.v[px.x + px.y * pc.out_w] = pixel;
}
