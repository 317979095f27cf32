#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Frame statistics of the particle system, pass 1 of 2: each workgroup of 256 slots writes
// one row of `partials`: the mass of each fluid's live particles (FLUIDS columns), their count
// (FLUIDS columns), then the largest |v|. Free slots (mass 0) count for nothing.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(constant_id = 2) const uint FLUIDS = 1u;
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Vec2s { vec2 v[]; };
layout(push_constant) uniform Push {
    Status status;
    Floats mass;
    Uints fluid;
    Vec2s vel;
    Floats partials;   // rows of 2 FLUIDS + 1 columns
    uint count;        // slots in use (the high-water mark)
    uint tag;
} pc;
#include "stats.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    uint t = gl_LocalInvocationID.x;
    float m = 0.0, speed = 0.0;
    uint f = 0xffffffffu;
    if (i < pc.count && pc.mass.v[i] > 0.0) {
        m = pc.mass.v[i];
        f = pc.fluid.v[i];
        speed = length(pc.vel.v[i]);
    }
    uint row = gl_WorkGroupID.x * (2u * FLUIDS + 1u);
    [[unroll]] for (uint k = 0u; k < FLUIDS; ++k) {
        float mass = reduce_sum(f == k ? m : 0.0);
        float n = reduce_sum(f == k ? 1.0 : 0.0);
        if (t == 0u) {
            pc.partials.v[row + k] = mass;
            pc.partials.v[row + FLUIDS + k] = n;
        }
    }
    float vmax = reduce_max(speed);
    if (t == 0u) pc.partials.v[row + 2u * FLUIDS] = vmax;
}
