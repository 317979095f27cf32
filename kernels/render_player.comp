#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Draws the player — a sponge — over the fluids, and the HUD over everything: per pixel, a
// rounded box with pores (procedural), darker and glossier as it gets wetter, tinted by the
// fluids it holds, with eyes that look where it walks; and a bar in the top-left corner that
// shows how full it is, split into the colours of what it holds, with the percentage in a
// 5x7 pixel font. Blends over the image in linear light.
#include "common.glsl"
#include "render.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;

// Mirrored by engine/interact/player_system.cpp PlayerDraw.
layout(buffer_reference, std430, buffer_reference_align = 16) buffer PlayerDraw {
    vec4 box;          // the sponge in world metres: min.xy, max.xy
    vec4 dry;          // linear colour of the dry sponge
    vec4 held;         // linear colour of the mix it holds (rgb), its share of the tint in w
    vec4 segments[8];  // the HUD bar: linear rgb and the fraction of capacity in w, in order
    vec2 domain;       // world size the image covers
    float wetness;     // 0 dry .. 1 soaked
    float fullness;    // held / capacity
    float facing;      // -1 left, +1 right
    float squash;      // 1 standing, < 1 crouching (the box is already lower)
    uint n_segments;
    uint percent;      // rounded fullness in %, 0..100
    uint hud;          // 0: draw no HUD
    uint source;       // 1: filling from an unlimited source (spout): the bar glows
    float time;        // s, for the glow
    float pad0;
};

layout(push_constant) uniform Push {
    Uints image;
    PlayerDraw draw;
    int out_w;
    int out_h;
    uint clear;
    uint style;   // STYLE_* (render.glsl): transparent frames composite with straight alpha
    int origin_x;   // the dispatch covers pixels from (origin_x, origin_y) on
    int origin_y;
    uint parts;     // 1: the sponge, 2: the HUD (3: both)
    uint pad1;
} pc;

// --- a tiny 5x7 font: digits, '%' -------------------------------------------------------
// Each glyph is 7 rows of 5 bits, the top row first, bit 4 the left column.
const uint FONT[11 * 7] = uint[](
    0x0Eu, 0x11u, 0x13u, 0x15u, 0x19u, 0x11u, 0x0Eu,   // 0
    0x04u, 0x0Cu, 0x04u, 0x04u, 0x04u, 0x04u, 0x0Eu,   // 1
    0x0Eu, 0x11u, 0x01u, 0x02u, 0x04u, 0x08u, 0x1Fu,   // 2
    0x1Fu, 0x02u, 0x04u, 0x02u, 0x01u, 0x11u, 0x0Eu,   // 3
    0x02u, 0x06u, 0x0Au, 0x12u, 0x1Fu, 0x02u, 0x02u,   // 4
    0x1Fu, 0x10u, 0x1Eu, 0x01u, 0x01u, 0x11u, 0x0Eu,   // 5
    0x06u, 0x08u, 0x10u, 0x1Eu, 0x11u, 0x11u, 0x0Eu,   // 6
    0x1Fu, 0x01u, 0x02u, 0x04u, 0x08u, 0x08u, 0x08u,   // 7
    0x0Eu, 0x11u, 0x11u, 0x0Eu, 0x11u, 0x11u, 0x0Eu,   // 8
    0x0Eu, 0x11u, 0x11u, 0x0Fu, 0x01u, 0x02u, 0x0Cu,   // 9
    0x18u, 0x19u, 0x02u, 0x04u, 0x08u, 0x13u, 0x03u);  // %

// Whether pixel (x, y) of a glyph cell (5 x 7, y from the top) is set.
bool glyph(uint g, int x, int y) {
    if (x < 0 || x >= 5 || y < 0 || y >= 7) return false;
    return ((FONT[g * 7u + uint(y)] >> uint(4 - x)) & 1u) != 0u;
}

float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }

// Signed distance to a rounded box (centre c, half size e, corner radius r).
float rounded_box(vec2 p, vec2 c, vec2 e, float r) {
    vec2 q = abs(p - c) - (e - vec2(r));
    return length(max(q, vec2(0.0))) + min(max(q.x, q.y), 0.0) - r;
}

// The sponge's colour and coverage at world point x (coverage 0 outside).
vec4 sponge(vec2 x, float pixel) {
    vec2 lo = pc.draw.box.xy, hi = pc.draw.box.zw;
    vec2 c = 0.5 * (lo + hi), e = 0.5 * (hi - lo);
    float r = 0.25 * min(e.x, e.y);
    float d = rounded_box(x, c, e, r);
    float coverage = 1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, d);
    if (coverage <= 0.0) return vec4(0.0);
    float w = clamp(pc.draw.wetness, 0.0, 1.0);
    // Local coordinates, 0..1 across the box: the pores stick to the sponge as it moves.
    vec2 u = (x - lo) / max(hi - lo, vec2(1e-6));
    vec3 base = mix(pc.draw.dry.rgb, pc.draw.held.rgb, pc.draw.held.w * w * 0.6);
    base *= 1.0 - 0.45 * w;                              // wetter is darker
    // Pores: a jittered grid of dark dots, 7 across.
    vec2 cell = u * vec2(7.0, 7.0 * e.y / max(e.x, 1e-6));
    vec2 id = floor(cell), f = fract(cell) - 0.5;
    vec2 jitter = vec2(hash(id), hash(id + 17.0)) - 0.5;
    float pore = length(f - 0.5 * jitter) - (0.12 + 0.1 * hash(id + 3.0));
    base *= mix(0.62, 1.0, smoothstep(-0.04, 0.04, pore));
    // Shading: lit from the upper left, a rim at the edge, a gloss that grows with wetness.
    float edge = smoothstep(-0.18 * min(e.x, e.y), 0.0, d);
    base *= 1.0 - 0.35 * edge;
    vec2 g = vec2(u.x - 0.28, u.y - 0.78);
    float gloss = exp(-dot(g, g) / 0.02) * (0.08 + 0.75 * w);
    base += vec3(gloss);
    // Eyes, looking where it walks.
    float facing = pc.draw.facing;
    for (int k = -1; k <= 1; k += 2) {
        vec2 eye = c + vec2((0.32 * float(k) + 0.12 * facing) * e.x, 0.35 * e.y * pc.draw.squash);
        float re = 0.16 * min(e.x, 1.6 * e.y);
        float de = length(x - eye) - re;
        base = mix(base, vec3(0.95), 1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, de));
        float dp = length(x - eye - vec2(0.45 * re * facing, -0.1 * re)) - 0.5 * re;
        base = mix(base, vec3(0.02), 1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, dp));
    }
    // A smile, wider when full.
    vec2 m = x - (c + vec2(0.12 * facing * e.x, -0.05 * e.y));
    float smile = abs(length(m + vec2(0.0, 0.25 * e.y)) - 0.3 * e.y) - 0.03 * e.y;
    float arc = step(m.y, -0.02 * e.y) * step(abs(m.x), (0.22 + 0.12 * pc.draw.fullness) * e.x);
    base = mix(base, vec3(0.15, 0.05, 0.02), arc * (1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, smile)));
    return vec4(base, coverage);
}

// The HUD's layout: font pixels per glyph pixel, the bar's top-left corner and size.
int hud_scale() { return max(1, min(pc.out_w, pc.out_h) / 160); }
ivec2 hud_size(int scale) { return ivec2(min(pc.out_w / 2, 70 * scale), 11 * scale); }
// Whether pixel px can be drawn by the HUD (its panel and the percentage beside the bar).
bool in_hud(ivec2 px) {
    int scale = hud_scale();
    ivec2 p = px - ivec2(6 * scale), size = hud_size(scale);
    return !(p.x < -2 * scale || p.y < -2 * scale || p.x > size.x + 30 * scale || p.y > size.y + 2 * scale);
}
// The HUD at pixel px (row 0 on top): a panel with the bar and the percentage.
vec4 hud(ivec2 px) {
    int scale = hud_scale();   // font pixels per glyph pixel
    ivec2 origin = ivec2(6 * scale, 6 * scale);
    ivec2 size = hud_size(scale);
    ivec2 p = px - origin;
    if (!in_hud(px)) return vec4(0.0);
    vec3 rgb = vec3(0.0);
    float a = 0.0;
    // Panel behind everything.
    if (p.x >= -2 * scale && p.x <= size.x + 29 * scale && p.y >= -2 * scale && p.y <= size.y + 2 * scale) {
        rgb = vec3(0.02);
        a = 0.55;
    }
    // The bar: its outline, then the segments from the left.
    bool inside = p.x >= 0 && p.y >= 0 && p.x < size.x && p.y < size.y;
    bool border = inside && (p.x < scale || p.y < scale || p.x >= size.x - scale || p.y >= size.y - scale);
    if (border) {
        rgb = vec3(0.9);
        a = 1.0;
    } else if (inside) {
        float f = (float(p.x) + 0.5) / float(size.x);
        rgb = vec3(0.08);
        a = 0.9;
        float start = 0.0;
        for (uint k = 0u; k < pc.draw.n_segments && k < 8u; ++k) {
            float share = pc.draw.segments[k].w;
            if (f >= start && f < start + share) {
                float shade = 0.85 + 0.15 * float(p.y < size.y / 2);
                rgb = pc.draw.segments[k].rgb * shade;
                if (pc.draw.source != 0u) rgb += vec3(0.15 + 0.15 * sin(6.0 * pc.draw.time));
            }
            start += share;
        }
    }
    // The percentage after the bar, right-aligned in three digits and '%'.
    ivec2 t = p - ivec2(size.x + 4 * scale, 2 * scale);
    int gx = t.x / scale, gy = t.y / scale;
    if (t.x >= 0 && t.y >= 0 && gy < 7) {
        int slot = gx / 6, col = gx % 6;
        uint value = min(pc.draw.percent, 100u);
        uint digits[3] = uint[](value / 100u, (value / 10u) % 10u, value % 10u);
        bool lit = false;
        if (slot < 3) {
            bool shown = slot == 2 || (slot == 1 && value >= 10u) || (slot == 0 && value >= 100u);
            lit = shown && glyph(digits[slot], col, gy);
        } else if (slot == 3) {
            lit = glyph(10u, col, gy);
        }
        if (lit) {
            rgb = vec3(1.0);
            a = 1.0;
        }
    }
    return vec4(rgb, a);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy) + ivec2(pc.origin_x, pc.origin_y);
    if (px.x >= pc.out_w || px.y >= pc.out_h) return;
    vec2 x = vec2((float(px.x) + 0.5) / float(pc.out_w), (float(pc.out_h - px.y) - 0.5) / float(pc.out_h)) * pc.draw.domain;
    float pixel = pc.draw.domain.x / float(pc.out_w);
    // Over an image, only the sponge's box (a pixel's margin for its soft edge) and the HUD
    // change: every other pixel is left as it is, neither read nor taken through the gamma.
    bool draw_sponge = (pc.parts & 1u) != 0u, draw_hud = (pc.parts & 2u) != 0u && pc.draw.hud != 0u;
    bool near_sponge = draw_sponge && all(greaterThanEqual(x, pc.draw.box.xy - vec2(pixel))) &&
                       all(lessThanEqual(x, pc.draw.box.zw + vec2(pixel)));
    if (pc.clear == 0u && !near_sponge && !(draw_hud && in_hud(px))) return;
    uint index = uint(px.x + px.y * pc.out_w);
    vec4 under = pc.clear != 0u ? vec4(0.0) : unpackUnorm4x8(pc.image.v[index]);
    vec3 rgb = decode_gamma(under.rgb);
    float alpha = under.a;
    // Transparent frames: premultiplied over the image so far, written back as straight alpha
    // (opaque frames keep alpha 1 and the mix below).
    bool transparent = (pc.style & STYLE_TRANSPARENT) != 0u;
    vec3 premultiplied = rgb * under.a;
    vec4 s = draw_sponge ? sponge(x, pixel) : vec4(0.0);
    rgb = mix(rgb, s.rgb, s.a);
    float covered = alpha;
    over(premultiplied, covered, s.rgb, s.a);
    alpha = max(alpha, s.a);
    if (draw_hud) {
        vec4 h = hud(px);
        rgb = mix(rgb, h.rgb, h.a);
        over(premultiplied, covered, h.rgb, h.a);
        alpha = max(alpha, h.a);
    }
    pc.image.v[index] = transparent ? pack_straight(premultiplied, covered) : packUnorm4x8(vec4(encode_gamma(rgb), alpha));
}
