#version 460
#extension GL_GOOGLE_include_directive : require
// add_source's velocity half on the MAC faces: each fluid face within 3r of the centre gains
// its component of dv times exp(-d^2/r^2), d measured from the face's own position (mac.glsl).
// The invocation at (i, j) of the box owns u(i, j) and v(i, j). The dye half is add_source.comp.
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;        // unused (add_source.comp adds the dye)
    Floats velocity;   // u and v face planes
    ivec2 lo;          // first (i, j) of the box this dispatch covers
    vec2 center;       // world position (m)
    vec2 dv;           // velocity change at the centre (m/s)
    float radius;      // m
    float amount;      // unused
    int layer;         // unused
    uint has_velocity;
} pc;
#include "grid.glsl"
#include "mac.glsl"

void add_face(int c, int axis, vec2 at, float dv) {
    if (face_solid(c, axis)) return;
    vec2 d = at - pc.center;
    float d2 = dot(d, d);
    if (d2 > 9.0 * pc.radius * pc.radius) return;
    int k = axis * cells() + c;
    pc.velocity.v[k] += exp(-d2 / (pc.radius * pc.radius)) * dv;
    check_finite(pc.velocity.v[k]);
}

void main() {
    ivec2 ij = pc.lo + ivec2(gl_GlobalInvocationID.xy);
    if (ij.x < 1 || ij.y < 1 || ij.x > pc.W || ij.y > pc.H) return;
    int c = idx(ij);
    add_face(c, 0, vec2(float(ij.x), float(ij.y) - 0.5) * pc.h, pc.dv.x);
    add_face(c, 1, vec2(float(ij.x) - 0.5, float(ij.y)) * pc.h, pc.dv.y);
}
