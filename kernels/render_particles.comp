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
// The neighbour loop's columns as texel buffers (docs/architecture.md "Kernels on llvmpipe"):
// 0 the cells' first entries, 1 their counts, 2 the particles sorted by cell, 3 the positions
// (two r32f texels a particle), 4 the masses, 5 the densities, 6 the fluids.
layout(set = 0, binding = 0, r32ui) uniform readonly uimageBuffer t_cell_start;
layout(set = 0, binding = 1, r32ui) uniform readonly uimageBuffer t_cell_count;
layout(set = 0, binding = 2, r32ui) uniform readonly uimageBuffer t_sorted;
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer t_pos;
layout(set = 0, binding = 4, r32f) uniform readonly imageBuffer t_mass;
layout(set = 0, binding = 5, r32f) uniform readonly imageBuffer t_density;
layout(set = 0, binding = 6, r32ui) uniform readonly uimageBuffer t_fluid;
// The solids (geometry.glsl Solid, 8 words each) as texels too: the shape as floats, the kind as a uint.
layout(set = 0, binding = 7, r32f) uniform readonly imageBuffer t_solid_f;
layout(set = 0, binding = 8, r32ui) uniform readonly uimageBuffer t_solid_u;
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
        // sph.glsl NEIGHBOURS_BEGIN's visit (the same cells, the same order) on the texel buffers.
        ivec2 c0 = cell_of(x);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec2 c = c0 + ivec2(dx, dy);
                if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, pc.sys.cells))) continue;
                int ci = int(cell_index(c));
                uint s = imageLoad(t_cell_start, ci).r, e = s + imageLoad(t_cell_count, ci).r;
                for (uint k = s; k < e; ++k) {
                    int j = int(imageLoad(t_sorted, int(k)).r);
                    float m = imageLoad(t_mass, j).r;
                    if (m > 0.0) {
                        vec2 d = x - vec2(imageLoad(t_pos, 2 * j).r, imageLoad(t_pos, 2 * j + 1).r);
                        float r2 = dot(d, d);
                        if (r2 < pc.sys.h2) {
                            float vol = m / imageLoad(t_density, j).r;
                            float q = pc.sys.h2 - r2;
                            float w = vol * pc.sys.poly6 * q * q * q;
                            phi += w;
                            grad += vol * pc.sys.grad_poly6 * q * q * d;
                            colour += w * pc.sys.fluids.f[imageLoad(t_fluid, j).r].color.rgb;
                        }
                    }
                }
            }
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
        Solid sk;
        int w = 8 * int(k);
        sk.shape = vec4(imageLoad(t_solid_f, w).r, imageLoad(t_solid_f, w + 1).r, imageLoad(t_solid_f, w + 2).r,
                        imageLoad(t_solid_f, w + 3).r);
        sk.kind = imageLoad(t_solid_u, w + 4).r;
        float dist = solid_distance(sk, x);
        float solid = 1.0 - smoothstep(-0.5 * pixel, 0.5 * pixel, dist);
        rgb = mix(rgb, pc.params.obstacle.rgb, solid);
        over(premultiplied, alpha, pc.params.obstacle.rgb, solid);
    }
    pc.image.v[index] = transparent ? pack_straight(premultiplied, alpha) : packUnorm4x8(vec4(encode_gamma(rgb), 1.0));
}
