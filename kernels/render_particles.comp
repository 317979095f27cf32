#version 460
#extension GL_GOOGLE_include_directive : require
// Draws the particle fluids as liquid: per pixel, the SPH colour field
// phi = sum_j m_j/rho_j W_poly6 over the neighbour grid (phi ~ 1 inside the fluid),
// thresholded with a soft edge; colour the weighted mix of the fluids there, lit from its
// gradient. Obstacles from their signed distances. Blends over the image (or the background).
// Transparent (style): over a background of alpha 0, the liquid's coverage is its alpha and
// the blend is premultiplied; obstacles may be left out, or drawn alone (a separate layer).
#include "common.glsl"
#include "render.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;


layout(push_constant) uniform Push {
    SPH_HEADER
    Uints image;
    RenderParams params;
    int out_w;
    int out_h;
    uint clear;
    uint style;   // STYLE_* (render.glsl)
    uint drawn_solids;   // the first solids are drawn; the rest draw themselves (the sponge)
    uint pad0;
} pc;
#include "sph.glsl"

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= pc.out_w || px.y >= pc.out_h) return;
    vec2 x = vec2((float(px.x) + 0.5) / float(pc.out_w), (float(pc.out_h - px.y) - 0.5) / float(pc.out_h)) * pc.sys.domain;
    uint index = uint(px.x + px.y * pc.out_w);
    bool transparent = (pc.style & STYLE_TRANSPARENT) != 0u;
    bool content = (pc.style & STYLE_OBSTACLES_ONLY) == 0u;
    bool obstacles = (pc.style & STYLE_NO_OBSTACLES) == 0u;
    // What is under this layer: the background, or the image so far (straight alpha).
    vec4 under = pc.clear != 0u ? vec4(pc.params.background.rgb, transparent ? 0.0 : 1.0) : unpackUnorm4x8(pc.image.v[index]);
    vec3 rgb = pc.clear != 0u ? under.rgb : decode_gamma(under.rgb);
    vec3 premultiplied = rgb * under.a;
    float alpha = under.a;

    float phi = 0.0;
    vec2 grad = vec2(0.0);
    vec3 colour = vec3(0.0);
    if (content) {
        NEIGHBOURS_BEGIN(x, j)
            float m = pc.sys.mass.v[j];
            if (m > 0.0) {
                vec2 d = x - pc.sys.pos.v[j];
                float r2 = dot(d, d);
                if (r2 < pc.sys.h2) {
                    float vol = m / pc.sys.density.v[j];
                    float q = pc.sys.h2 - r2;
                    float w = vol * pc.sys.poly6 * q * q * q;
                    phi += w;
                    grad += vol * pc.sys.grad_poly6 * q * q * d;
                    colour += w * pc.sys.fluids.f[pc.sys.fluid.v[j]].color.rgb;
                }
            }
        NEIGHBOURS_END
    }
    float coverage = smoothstep(0.3, 0.55, phi);
    if (coverage > 0.0) {
        vec3 base = colour / max(phi, 1e-6);
        // A surface normal from the colour field's gradient, lit from the upper left, and a
        // bright rim where the field falls off: reads as liquid rather than as dots.
        vec3 n = normalize(vec3(-grad * pc.sys.h * 0.35, 1.0));
        float light = 0.78 + 0.3 * max(dot(n, normalize(vec3(-0.4, 0.6, 0.7))), 0.0);
        float rim = 1.0 - smoothstep(0.45, 0.9, phi);
        // Clamped to 1 before it is blended, as a straight-alpha frame must store it: so a
        // transparent frame over the background gives the opaque frame.
        vec3 liquid = min(base * light + 0.18 * rim * vec3(1.0), vec3(1.0));
        rgb = mix(rgb, liquid, coverage);
        over(premultiplied, alpha, liquid, coverage);
    }
    float pixel = pc.sys.domain.x / float(pc.out_w);
    for (uint k = 0u; obstacles && k < pc.drawn_solids; ++k) {
        float dist = solid_distance(pc.sys.solids.s[k], x);
        float solid = 1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, dist);
        rgb = mix(rgb, pc.params.obstacle.rgb, solid);
        over(premultiplied, alpha, pc.params.obstacle.rgb, solid);
    }
    pc.image.v[index] = transparent ? pack_straight(premultiplied, alpha) : packUnorm4x8(vec4(encode_gamma(rgb), 1.0));
}
