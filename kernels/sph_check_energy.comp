#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The energy and speed monitor, step 2: one workgroup sums the partials of sph_sum_energy in
// a fixed order into E (mechanical energy), S (removed by kill zones), W (work of moving
// obstacles), M (mass), then thread 0, by mode (flags):
//   0 start: budget = E (the energy at t = 0, after the first import);
//   1 before the host's writes: keep E;
//   2 after them: budget += E - E_before (edits, removals and impulses change it by what
//     they did);
//   3 check, at the end of a step: budget += e_in (what this step's new particles brought,
//     computed on the host) - S + W (W also holds the lift of masses the host raised,
//     sph_edit.comp); a blow-up when
//       E > energy_margin budget + slack M   (slack = 1e-4 (|g| H_domain + v_src^2 + (h / 1 s)^2):
//       the rounding of a tiny budget), or the frame's peak speed > speed_bound;
//     reported into the status header (what, value, bound) by the first pass that fires.
// Persistent words in sys.monitor: [0] budget, [1] E before the host's writes (float bits),
// [2] the highest live particle's potential since the last check (sph_sum_energy.comp;
// cleared at modes 0 and 3).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push {
    SPH_HEADER
    uint flags;           // the mode
    uint groups;          // partials to sum
    float e_in;           // mode 3
    float energy_margin;  // mode 3; 0: off
    float speed_bound;    // mode 3; 0: off
    float slack;          // mode 3: per unit mass, the rounding floor of a tiny budget
} pc;
#include "sph.glsl"

shared vec4 partial[256];

void flag(uint what, float value, float bound) {
    uint first = atomicMin(pc.status.monitor_tag, pc.tag);
    if (first > pc.tag) {
        pc.status.monitor_what = what;
        pc.status.monitor_value = floatBitsToUint(value);
        pc.status.monitor_bound = floatBitsToUint(bound);
    }
}

void main() {
    uint t = gl_LocalInvocationID.x;
    vec4 s = vec4(0.0);
    for (uint g = t; g < pc.groups; g += 256u) {
        uint o = 4u * g;
        s += vec4(pc.sys.partials.v[o], pc.sys.partials.v[o + 1u], pc.sys.partials.v[o + 2u], pc.sys.partials.v[o + 3u]);
    }
    partial[t] = s;
    barrier();
    for (uint w = 128u; w > 0u; w >>= 1) {
        if (t < w) partial[t] += partial[t + w];
        barrier();
    }
    if (t != 0u) return;
    vec4 sum = partial[0];
    float E = sum.x;
    float budget = uintBitsToFloat(pc.sys.monitor.v[0]);
    if (pc.flags == 0u) {
        pc.sys.monitor.v[0] = floatBitsToUint(E);
        pc.sys.monitor.v[2] = 0u;
        return;
    }
    if (pc.flags == 1u) {
        pc.sys.monitor.v[1] = floatBitsToUint(E);
        return;
    }
    if (pc.flags == 2u) {
        pc.sys.monitor.v[0] = floatBitsToUint(budget + E - uintBitsToFloat(pc.sys.monitor.v[1]));
        return;
    }
    budget += pc.e_in - sum.y + sum.z;
    pc.sys.monitor.v[0] = floatBitsToUint(budget);
    pc.sys.monitor.v[2] = 0u;
    float bound = pc.energy_margin * budget + pc.slack * sum.w;
    if (pc.energy_margin > 0.0 && E > bound) flag(1u, E, bound);
    float vmax = uintBitsToFloat(pc.stats.max_speed);
    if (pc.speed_bound > 0.0 && vmax > pc.speed_bound) flag(2u, vmax, pc.speed_bound);
}
