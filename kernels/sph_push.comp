#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Push: an impulse from the host (a blast, a paddle, a player's hand): every live particle
// within `radius` of `center` gains dv * (1 - r/radius)^2, smoothly zero at the rim.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push {
    SPH_HEADER
    vec2 center;
    vec2 dv;
    float radius;
} pc;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    float r = length(pc.sys.pos.v[i] - pc.center);
    if (r >= pc.radius) return;
    float w = 1.0 - r / pc.radius;
    vec2 v = pc.sys.vel.v[i] + w * w * pc.dv;
    pc.sys.vel.v[i] = v;
    check_finite(v.x + v.y);
}
