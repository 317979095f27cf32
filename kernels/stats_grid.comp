#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Frame statistics of the grid, pass 1 of 2: each workgroup of 256 cells (of all (W+2)(H+2),
// in storage order) writes one row of `partials`: the dye of each layer summed over its fluid
// cells (LAYERS columns), then the largest |u| of a fluid cell (0 without a velocity field):
// collocated, the cell's own (u, v); MAC, the mean of its two faces on each axis (u(i,j) is
// cell (i,j)'s east face, v(i,j) its north face; docs/kernels.md "MAC layout"), interior only.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(constant_id = 2) const uint LAYERS = 1u;
layout(constant_id = 3) const bool MAC = false;
layout(push_constant) uniform Push {
    GRID_HEADER
    Floats dye;        // LAYERS planes (unused when LAYERS is 0)
    Floats velocity;   // u and v planes
    Floats partials;   // rows of LAYERS + 1 columns
    uint has_velocity;
} pc;
#include "grid.glsl"
#include "stats.glsl"

void main() {
    int c = int(gl_GlobalInvocationID.x);
    uint t = gl_LocalInvocationID.x;
    bool fluid = c < cells() && !is_solid(c);
    uint row = gl_WorkGroupID.x * (LAYERS + 1u);
    [[unroll]] for (uint k = 0u; k < LAYERS; ++k) {
        float total = reduce_sum(fluid ? pc.dye.v[int(k) * cells() + c] : 0.0);
        if (t == 0u) pc.partials.v[row + k] = total;
    }
    float speed = 0.0;
    if (fluid && pc.has_velocity != 0u) {
        if (MAC) {
            int i = c % stride(), j = c / stride();
            if (i >= 1 && i <= pc.W && j >= 1 && j <= pc.H) {
                float u = 0.5 * (pc.velocity.v[c - 1] + pc.velocity.v[c]);
                float v = 0.5 * (pc.velocity.v[cells() + c - stride()] + pc.velocity.v[cells() + c]);
                speed = length(vec2(u, v));
            }
        } else {
            speed = length(vec2(pc.velocity.v[c], pc.velocity.v[cells() + c]));
        }
    }
    float vmax = reduce_max(speed);
    if (t == 0u) pc.partials.v[row + LAYERS] = vmax;
}
