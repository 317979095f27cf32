#version 460
#extension GL_GOOGLE_include_directive : require
// Stam's add_source for one splat or emitter: Gaussian weight exp(-d^2/r^2) on the cells
// within 3r of the centre, dye into one layer and a velocity change into (u, v).
#include "common.glsl"
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;        // dye field (layer planes), or 0 when layer < 0
    Floats velocity;   // (u, v) planes, or 0 when has_velocity == 0
    ivec2 lo;          // first cell of the box this dispatch covers
    vec2 center;       // world position (m)
    vec2 dv;           // velocity change at the centre (m/s)
    float radius;      // m
    float amount;      // dye added at the centre
    int layer;
    uint has_velocity;
} pc;
#include "grid.glsl"

void main() {
    ivec2 ij = pc.lo + ivec2(gl_GlobalInvocationID.xy);
    if (ij.x < 1 || ij.y < 1 || ij.x > pc.W || ij.y > pc.H) return;
    int c = idx(ij);
    if (is_solid(c)) return;
    vec2 centre_of_cell = (vec2(ij) - 0.5) * pc.h;
    vec2 d = centre_of_cell - pc.center;
    float d2 = dot(d, d);
    if (d2 > 9.0 * pc.radius * pc.radius) return;
    float w = exp(-d2 / (pc.radius * pc.radius));
    if (pc.layer >= 0) {
        int k = pc.layer * cells() + c;
        pc.dye.v[k] += w * pc.amount;
        check_finite(pc.dye.v[k]);
    }
    if (pc.has_velocity != 0u) {
        pc.velocity.v[c] += w * pc.dv.x;
        pc.velocity.v[cells() + c] += w * pc.dv.y;
        check_finite(pc.velocity.v[c] + pc.velocity.v[cells() + c]);
    }
}
