#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Advection on the staggered (MAC) layout (docs/kernels.md "MAC layout"), one stage of
// advect_hq.comp's schemes per dispatch (FORWARD, MACCORMACK, BFECC_MID, BFECC_FINAL; the
// semi-Lagrangian step is FORWARD alone), bilinear or monotone cubic (CUBIC).
//   FACES 0: a cell-centred field (dye layers) traced from the cell centres, one group of planes
//            per dispatch (each buffer's plane map: common.glsl group_plane);
//   FACES 1: the u, v face planes (self-advection), each traced from its own face (maps unused).
// The velocity at a point is each face plane sampled bilinearly at the point (mac.glsl's
// offsets; the face range clamped, taps inside solids dropped, weights renormalised; the faces
// on a solid's boundary hold 0 and count). The advected plane is sampled over all four taps,
// a dropped one (a face inside the solids, a solid cell) holding the boundary rule's ghost,
// which ghost_fill.comp writes around the stages (docs/kernels.md "Advection near solids");
// a stage falls back as advect_hq.comp's only where no tap is kept. Solid faces are written 0.
// CUBIC: the advected plane (never the tracing velocity) is sampled by advect_hq.comp's
// monotone cubic (Fritsch-Carlson limited Hermite, rows then the column) over the 4x4 taps
// around the point on that plane's own lattice: the cell centres for dye, the u or v faces for
// the face planes. It falls back to the bilinear above when the 4x4 leaves the lattice (cells
// [0, W+1] x [0, H+1]; faces [0, W] x [0, H]) or one tap is dropped (a solid cell; a face
// inside the solids). The limiter's clamp stays the 2x2 bilinear taps' range (a dye's kept
// taps only).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint PLANES = 1u;
layout(constant_id = 3) const uint FACES = 0u;
layout(constant_id = 4) const uint STAGE = 0u;
layout(constant_id = 5) const uint RK2 = 0u;     // 1: midpoint back-trace, 0: Euler
layout(constant_id = 6) const uint CUBIC = 0u;   // 1: monotone cubic, 0: bilinear
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dst;
    Floats src;        // phi^n
    Floats aux;        // A(phi^n), or the BFECC_MID field (unused by FORWARD)
    Floats velocity;   // u, v face planes that trace the points
    float dt;
    uint src_map, dst_map, aux_map;   // FACES 0: plane p of the group in each buffer
} pc;
#include "grid.glsl"
#include "mac.glsl"

const uint STAGE_FORWARD = 0u;
const uint STAGE_MACCORMACK = 1u;
const uint STAGE_BFECC_MID = 2u;
const uint STAGE_BFECC_FINAL = 3u;

struct Taps {
    int c00;       // storage index of the lower-left tap
    vec2 f;        // the point's fraction past it
    vec4 w;        // (00, 10, 01, 11), dropped taps 0 (the tracing velocity's renormalised taps)
    float wsum;
    vec4 wb;       // the plain bilinear weights (the stages: dropped taps hold their ghosts)
    bvec4 dropped; // a face inside the solids, a solid cell
    bool any;      // a tap is kept
    bool cubic;    // the 4x4 monotone cubic applies
};

// Face plane `axis` at grid point p: its index-space point, clamped to the face range
// [0, W] x [1, H] (u) or [1, W] x [0, H] (v), lower-left tap at most one short of the top.
// `cubic`: whether the point may take the monotone cubic (never for the tracing velocity).
Taps taps_face(vec2 p, int axis, bool cubic) {
    vec2 q = p - (axis == 0 ? vec2(0.5, 0.0) : vec2(0.0, 0.5));
    vec2 lo = axis == 0 ? vec2(0.0, 1.0) : vec2(1.0, 0.0);
    vec2 hi = vec2(pc.W, pc.H);
    q = clamp(q, lo, hi);
    ivec2 i0 = min(ivec2(floor(q)), ivec2(hi) - 1);
    vec2 f = q - vec2(i0);
    Taps t;
    t.c00 = idx(i0);
    t.f = f;
    int c10 = t.c00 + 1, c01 = t.c00 + stride(), c11 = c01 + 1;
    t.w = vec4(face_inside(t.c00, axis) ? 0.0 : (1.0 - f.x) * (1.0 - f.y), face_inside(c10, axis) ? 0.0 : f.x * (1.0 - f.y),
               face_inside(c01, axis) ? 0.0 : (1.0 - f.x) * f.y, face_inside(c11, axis) ? 0.0 : f.x * f.y);
    t.wsum = t.w.x + t.w.y + t.w.z + t.w.w;
    t.wb = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
    t.dropped = bvec4(face_inside(t.c00, axis), face_inside(c10, axis), face_inside(c01, axis), face_inside(c11, axis));
    t.any = !all(t.dropped);
    t.cubic = false;
    if (CUBIC != 0u && cubic && i0.x >= 1 && i0.y >= 1 && i0.x + 2 <= pc.W && i0.y + 2 <= pc.H) {
        bool kept = true;
        [[unroll]] for (int dj = -1; dj <= 2; ++dj)
            [[unroll]] for (int di = -1; di <= 2; ++di) kept = kept && !face_inside(idx(i0 + ivec2(di, dj)), axis);
        t.cubic = kept;
    }
    return t;
}

// A cell field at grid point p (in [0.5, W + 0.5] x [0.5, H + 0.5]): advect.comp's taps.
Taps taps_cell(vec2 p) {
    ivec2 i0 = ivec2(floor(p));
    vec2 f = p - vec2(i0);
    Taps t;
    t.c00 = idx(i0);
    t.f = f;
    int c10 = t.c00 + 1, c01 = t.c00 + stride(), c11 = c01 + 1;
    bool s00 = is_solid(t.c00), s10 = is_solid(c10), s01 = is_solid(c01), s11 = is_solid(c11);
    t.w = vec4(s00 ? 0.0 : (1.0 - f.x) * (1.0 - f.y), s10 ? 0.0 : f.x * (1.0 - f.y), s01 ? 0.0 : (1.0 - f.x) * f.y,
               s11 ? 0.0 : f.x * f.y);
    t.wsum = t.w.x + t.w.y + t.w.z + t.w.w;
    t.wb = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
    t.dropped = bvec4(s00, s10, s01, s11);
    t.any = !all(t.dropped);
    t.cubic = false;
    if (CUBIC != 0u && i0.x >= 1 && i0.y >= 1 && i0.x + 2 <= pc.W + 1 && i0.y + 2 <= pc.H + 1) {
        bool fluid = true;
        [[unroll]] for (int dj = -1; dj <= 2; ++dj)
            [[unroll]] for (int di = -1; di <= 2; ++di) fluid = fluid && !is_solid(idx(i0 + ivec2(di, dj)));
        t.cubic = fluid;
    }
    return t;
}

// advect_hq.comp's Fritsch-Carlson slope: 0 at an extremum, else the central slope capped at 3x
// each side's difference.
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

vec4 tap_values(Floats x, int base, Taps t) {
    int c00 = base + t.c00, c01 = c00 + stride();
    return vec4(x.v[c00], x.v[c00 + 1], x.v[c01], x.v[c01 + 1]);
}

// The stages' interpolant: the cubic, else bilinear over the four taps, a dropped one holding
// its ghost (ghost_fill.comp writes them around the stages); `fallback` where none is kept.
float interpolate(Floats x, int base, Taps t, float fallback) {
    if (t.cubic) {
        float row[4];
        [[unroll]] for (int k = 0; k < 4; ++k) {
            int r = base + t.c00 + (k - 1) * stride() - 1;
            row[k] = hermite(x.v[r], x.v[r + 1], x.v[r + 2], x.v[r + 3], t.f.x);
        }
        return hermite(row[0], row[1], row[2], row[3], t.f.y);
    }
    if (!t.any) return fallback;
    return dot(t.wb, tap_values(x, base, t));
}

// The tracing velocity's interpolant: bilinear over the kept taps, renormalised.
float interpolate_kept(Floats x, int base, Taps t, float fallback) {
    if (t.wsum < 1e-6) return fallback;
    int c00 = base + t.c00, c01 = c00 + stride();
    return (t.w.x * x.v[c00] + t.w.y * x.v[c00 + 1] + t.w.z * x.v[c01] + t.w.w * x.v[c01 + 1]) / t.wsum;
}

// The limiter's range: a face plane's four taps with their ghosts (the reflected normal
// component bounds the flow towards a solid), a cell plane's (a dye's) kept taps only.
vec2 tap_range(Floats x, int base, Taps t) {
    vec4 q = tap_values(x, base, t);
    vec4 lo = q, hi = q;
    if (FACES == 0u) {
        lo = mix(q, vec4(3.0e38), t.dropped);
        hi = mix(q, vec4(-3.0e38), t.dropped);
    }
    return vec2(min(min(lo.x, lo.y), min(lo.z, lo.w)), max(max(hi.x, hi.y), max(hi.z, hi.w)));
}

vec2 velocity_at(vec2 p, vec2 fallback) {
    return vec2(interpolate_kept(pc.velocity, 0, taps_face(p, 0, false), fallback.x),
                interpolate_kept(pc.velocity, cells(), taps_face(p, 1, false), fallback.y));
}

vec2 clamp_domain(vec2 p) { return clamp(p, vec2(0.5), vec2(pc.W, pc.H) + 0.5); }

// From grid point g (velocity vel there) along dir * dt (dir -1: back, +1: ahead).
vec2 trace(vec2 g, vec2 vel, float dir) {
    if (RK2 != 0u) vel = velocity_at(clamp_domain(g + dir * (0.5 * pc.dt * vel / pc.h)), vel);
    return clamp_domain(g + dir * (pc.dt * vel / pc.h));
}

// The stage's value at point k of src plane base (aux plane abase), given its back and ahead taps.
float stage_value(int base, int abase, int k, Taps back, Taps ahead) {
    float phi = pc.src.v[base + k];
    if (STAGE == STAGE_FORWARD) return interpolate(pc.src, base, back, phi);
    if (STAGE == STAGE_MACCORMACK) {
        float forward = pc.aux.v[abase + k];
        if (!(back.any && ahead.any)) return forward;
        vec2 range = tap_range(pc.src, base, back);
        return clamp(forward + 0.5 * (phi - interpolate(pc.aux, abase, ahead, forward)), range.x, range.y);
    }
    if (STAGE == STAGE_BFECC_MID) {
        if (!ahead.any) return phi;
        return phi + 0.5 * (phi - interpolate(pc.aux, abase, ahead, pc.aux.v[abase + k]));
    }
    if (!back.any) return phi;
    vec2 range = tap_range(pc.src, base, back);
    return clamp(interpolate(pc.aux, abase, back, pc.aux.v[abase + k]), range.x, range.y);
}

const bool AHEAD = STAGE == STAGE_MACCORMACK || STAGE == STAGE_BFECC_MID;

void main() {
    ivec2 ij;
    if (!interior_cell(ij)) return;
    int c = idx(ij);
    if (FACES != 0u) {
        [[unroll]] for (int axis = 0; axis < 2; ++axis) {
            int base = axis * cells();
            float value = 0.0;
            if (!face_solid(c, axis)) {
                vec2 g = vec2(ij) + (axis == 0 ? vec2(0.5, 0.0) : vec2(0.0, 0.5));
                vec2 vel = velocity_at(g, vec2(0.0));
                Taps back = taps_face(trace(g, vel, -1.0), axis, true);
                Taps ahead = back;
                if (AHEAD) ahead = taps_face(trace(g, vel, 1.0), axis, true);
                value = stage_value(base, base, c, back, ahead);
            }
            pc.dst.v[base + c] = value;
            check_finite(value);
        }
        return;
    }
    if (is_solid(c)) return;
    vec2 g = vec2(ij);
    vec2 vel = velocity_at(g, vec2(0.0));
    Taps back = taps_cell(trace(g, vel, -1.0));
    Taps ahead = back;
    if (AHEAD) ahead = taps_cell(trace(g, vel, 1.0));
    [[unroll]] for (uint p = 0u; p < PLANES; ++p) {
        float value = stage_value(group_plane(pc.src_map, p) * cells(), group_plane(pc.aux_map, p) * cells(), c, back, ahead);
        pc.dst.v[group_plane(pc.dst_map, p) * cells() + c] = value;
        check_finite(value);
    }
}
