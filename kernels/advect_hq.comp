#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The sharper advection schemes (docs/kernels.md "Advection schemes"), one stage per dispatch:
//   FORWARD      dst = A(src): the semi-Lagrangian step with the chosen interpolant
//   MACCORMACK   dst = clamp(aux + (src - A^R(aux)) / 2) with aux = A(src) (Selle et al. 2008)
//   BFECC_MID    dst = src + (src - A^R(aux)) / 2 with aux = A(src)
//   BFECC_FINAL  dst = clamp(A(aux)) with aux the BFECC_MID field
// A traces back from the cell centre through the velocity at the cell (RK2: at the midpoint
// of the trace, sampled bilinearly over the fluid taps), A^R forward. The
// clamp is to the four bilinear taps of src around the back trace. A solid tap of the bilinear
// interpolant and of the clamp holds the boundary rule's ghost (docs/kernels.md "Advection
// near solids"), which ghost_fill.comp writes into src's and aux's solid cells around the
// stages: its fluid neighbours' values, the velocity component normal to the shared face
// reflected, so the schemes keep their correction up to walls and obstacles. Only where no
// tap of a 2x2 is fluid does a stage fall back: to A(src) for MACCORMACK and BFECC_FINAL, to
// src for BFECC_MID. A dispatch advects one group of planes
// (the layers that share a scheme and interpolant); each buffer has its plane map (common.glsl
// group_plane). The cubic interpolant falls back to the ghost-filled bilinear when one of its
// 16 taps is solid.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint PLANES = 1u;
layout(constant_id = 3) const uint CUBIC = 0u;   // 1: monotone cubic, 0: bilinear
layout(constant_id = 4) const uint STAGE = 0u;
layout(constant_id = 5) const uint RK2 = 0u;     // 1: midpoint back-trace, 0: Euler (Stam)
layout(constant_id = 6) const uint KINDS = 0u;   // 2 bits per plane of the field: KIND_SCALAR, KIND_U, KIND_V
// The fields and the solid mask are storage texel buffers (pushed descriptors; pressure.comp
// says why).
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer dst;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer src;        // phi^n
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer aux;        // A(phi^n), or the BFECC_MID field (unused by FORWARD)
layout(set = 0, binding = 3, r32f) uniform readonly imageBuffer velocity;   // (u, v) planes that trace the cells
layout(set = 0, binding = 4, r32ui) uniform readonly uimageBuffer solid;    // per cell: 1 solid (GridFluid::solid_)
layout(push_constant) uniform Push {
    GRID_HEADER
    float dt;
    uint src_map, dst_map, aux_map;   // plane p of the group in each buffer (common.glsl group_plane)
    uint dst_first, aux_first;        // the buffer's plane that its map's plane 0 is (a compact scratch run)
} pc;
#include "grid.glsl"

bool solid_at(int c) { return imageLoad(solid, c).r != 0u; }
float velocity_word(int c) { return imageLoad(velocity, c).r; }
// The interpolated fields: SRC or AUX (a constant at every call, so the other load folds away).
const uint SRC = 0u;
const uint AUX = 1u;
float field(uint x, int k) { return x == SRC ? imageLoad(src, k).r : imageLoad(aux, k).r; }

const uint STAGE_FORWARD = 0u;
const uint STAGE_MACCORMACK = 1u;
const uint STAGE_BFECC_MID = 2u;
const uint STAGE_BFECC_FINAL = 3u;

vec2 velocity_at(vec2 p, vec2 fallback);

vec2 trace(ivec2 ij, int c, float dir) {
    vec2 vel = vec2(velocity_word(c), velocity_word(cells() + c));
    if (RK2 != 0u) vel = velocity_at(clamp(vec2(ij) + dir * (0.5 * pc.dt * vel / pc.h), vec2(0.5), vec2(pc.W, pc.H) + 0.5), vel);
    vec2 p = vec2(ij) + dir * (pc.dt * vel / pc.h);
    return clamp(p, vec2(0.5), vec2(pc.W, pc.H) + 0.5);
}

// Where a point samples: its bilinear cell and weights, which taps are solid, whether any is
// fluid, and whether the 4x4 cubic stencil is available (inside the array, all fluid).
struct Taps {
    ivec2 i0;
    vec2 f;
    vec4 w;        // bilinear weights of (00, 10, 01, 11)
    bvec4 solid;
    bool any;
    bool cubic;
};

Taps taps_at(vec2 p) {
    Taps t;
    t.i0 = ivec2(floor(p));
    t.f = p - vec2(t.i0);
    int c00 = idx(t.i0), c10 = c00 + 1, c01 = c00 + stride(), c11 = c01 + 1;
    t.solid = bvec4(solid_at(c00), solid_at(c10), solid_at(c01), solid_at(c11));
    t.w = vec4((1.0 - t.f.x) * (1.0 - t.f.y), t.f.x * (1.0 - t.f.y), (1.0 - t.f.x) * t.f.y, t.f.x * t.f.y);
    t.any = !all(t.solid);
    t.cubic = false;
    if (CUBIC != 0u && t.i0.x >= 1 && t.i0.y >= 1 && t.i0.x + 2 <= pc.W + 1 && t.i0.y + 2 <= pc.H + 1) {
        bool fluid = true;
        [[unroll]] for (int dj = -1; dj <= 2; ++dj)
            [[unroll]] for (int di = -1; di <= 2; ++di) fluid = fluid && !solid_at(idx(t.i0 + ivec2(di, dj)));
        t.cubic = fluid;
    }
    return t;
}

// Fritsch-Carlson: 0 at an extremum, else the central slope capped at 3x each side's difference.
float limited_slope(float left, float right) {
    if (!(left * right > 0.0)) return 0.0;
    float m = min(abs(left + right) * 0.5, 3.0 * min(abs(left), abs(right)));
    return right > 0.0 ? m : -m;
}

float hermite(float f0, float f1, float f2, float f3, float t) {
    float m1 = limited_slope(f1 - f0, f2 - f1), m2 = limited_slope(f2 - f1, f3 - f2);
    float t2 = t * t, t3 = t2 * t;
    return (2.0 * t3 - 3.0 * t2 + 1.0) * f1 + (t3 - 2.0 * t2 + t) * m1 + (3.0 * t2 - 2.0 * t3) * f2 + (t3 - t2) * m2;
}

// The four taps' values (00, 10, 01, 11). A solid tap holds its ghost: ghost_fill.comp writes
// them into the solid cells of src and aux before a stage reads them and clears them after.
vec4 tap_values(uint x, int base, Taps t) {
    int c00 = base + idx(t.i0), c01 = c00 + stride();
    return vec4(field(x, c00), field(x, c00 + 1), field(x, c01), field(x, c01 + 1));
}

float interpolate(uint x, int base, Taps t, float fallback) {
    if (t.cubic) {
        float row[4];
        [[unroll]] for (int k = 0; k < 4; ++k) {
            int r = base + idx(t.i0 + ivec2(-1, k - 1));
            row[k] = hermite(field(x, r), field(x, r + 1), field(x, r + 2), field(x, r + 3), t.f.x);
        }
        return hermite(row[0], row[1], row[2], row[3], t.f.y);
    }
    if (!t.any) return fallback;
    return dot(t.w, tap_values(x, base, t));
}

// The velocity at a point: bilinear over the fluid taps, renormalised; `fallback` where no
// tap is fluid (as the scalar interpolant falls back).
vec2 velocity_at(vec2 p, vec2 fallback) {
    ivec2 i0 = ivec2(floor(p));
    vec2 f = p - vec2(i0);
    int c00 = idx(i0), c10 = c00 + 1, c01 = c00 + stride(), c11 = c01 + 1;
    vec4 w = vec4(solid_at(c00) ? 0.0 : (1.0 - f.x) * (1.0 - f.y), solid_at(c10) ? 0.0 : f.x * (1.0 - f.y),
                  solid_at(c01) ? 0.0 : (1.0 - f.x) * f.y, solid_at(c11) ? 0.0 : f.x * f.y);
    float wsum = w.x + w.y + w.z + w.w;
    if (wsum < 1e-6) return fallback;
    int n = cells();
    float u = w.x * velocity_word(c00) + w.y * velocity_word(c10) + w.z * velocity_word(c01) +
              w.w * velocity_word(c11);
    float v = w.x * velocity_word(n + c00) + w.y * velocity_word(n + c10) + w.z * velocity_word(n + c01) +
              w.w * velocity_word(n + c11);
    return vec2(u, v) / wsum;
}

// The limiter's range: the extrema of the fluid taps for a scalar (a dye gets no value its
// neighbourhood does not hold), of the ghost-filled taps for a velocity component (the
// reflected normal component bounds the flow towards a wall).
vec2 tap_range(uint x, int base, Taps t, uint kind) {
    vec4 q = tap_values(x, base, t);
    vec4 lo = q, hi = q;
    if (kind == KIND_SCALAR) {
        lo = mix(q, vec4(3.0e38), t.solid);
        hi = mix(q, vec4(-3.0e38), t.solid);
    }
    return vec2(min(min(lo.x, lo.y), min(lo.z, lo.w)), max(max(hi.x, hi.y), max(hi.z, hi.w)));
}

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (solid_at(c)) return;
    Taps back = taps_at(trace(ij, c, -1.0));
    Taps ahead = back;
    if (STAGE == STAGE_MACCORMACK || STAGE == STAGE_BFECC_MID) ahead = taps_at(trace(ij, c, 1.0));
    [[unroll]] for (uint p = 0u; p < PLANES; ++p) {
        int q = group_plane(pc.src_map, p);   // the plane of the field, whose kind it has
        uint kind = (KINDS >> (2u * uint(q))) & 3u;
        int b = q * cells(), ba = (group_plane(pc.aux_map, p) + int(pc.aux_first)) * cells();
        float phi = field(SRC, b + c);
        float value;
        if (STAGE == STAGE_FORWARD) {
            value = interpolate(SRC, b, back, phi);
        } else if (STAGE == STAGE_MACCORMACK) {
            float forward = field(AUX, ba + c);
            value = forward;
            if (back.any && ahead.any) {
                vec2 range = tap_range(SRC, b, back, kind);
                value = clamp(forward + 0.5 * (phi - interpolate(AUX, ba, ahead, forward)), range.x, range.y);
            }
        } else if (STAGE == STAGE_BFECC_MID) {
            value = phi;
            if (ahead.any) value = phi + 0.5 * (phi - interpolate(AUX, ba, ahead, field(AUX, ba + c)));
        } else {
            if (back.any) {
                vec2 range = tap_range(SRC, b, back, kind);
                value = clamp(interpolate(AUX, ba, back, field(AUX, ba + c)), range.x, range.y);
            } else {
                value = phi;
            }
        }
        imageStore(dst, (group_plane(pc.dst_map, p) + int(pc.dst_first)) * cells() + c, vec4(value));
        check_finite(value);
    }
}
