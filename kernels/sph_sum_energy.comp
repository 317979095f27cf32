#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The energy and speed monitor, step 1 ("check_energy", docs/stability.md): per workgroup of
// 256 threads, partial sums over 1024 consecutive slots of the mechanical energy
// m (|v|^2 / 2 + phi(x)), the energy kill zones removed this step (sink), the work moving
// obstacles did this step, and the mass. Fixed order (each thread sums its 4 slots in order,
// then a tree in shared memory): the same sums on every run, no float atomics. Also the
// highest live particle's potential into sys.monitor[2] (an atomic max of non-negative float
// bits: order-free), which sph_check_energy clears at the end of every step: at the "edit"
// pass it is the top of the fluid as the measure before the host's writes saw it
// (sph_edit.comp, the lift of a raised mass).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x = 256) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"
#include "sph_solver.glsl"

shared vec4 partial[256];

void main() {
    uint t = gl_LocalInvocationID.x, base = gl_WorkGroupID.x * 1024u;
    vec4 s = vec4(0.0);
    for (uint q = 0u; q < 4u; ++q) {
        uint i = base + q * 256u + t;
        if (i >= pc.count) break;
        float m = pc.sys.mass.v[i];
        float e = m > 0.0 ? energy_of(m, pc.sys.pos.v[i], pc.sys.vel.v[i]) : 0.0;
        if (m > 0.0) atomicMax(pc.sys.monitor.v[2], floatBitsToUint(max(potential(pc.sys.pos.v[i]), 0.0)));
        s += vec4(e, pc.sys.sink.v[i], pc.sys.work.v[i], max(m, 0.0));
    }
    partial[t] = s;
    barrier();
    for (uint w = 128u; w > 0u; w >>= 1) {
        if (t < w) partial[t] += partial[t + w];
        barrier();
    }
    if (t == 0u) {
        uint o = 4u * gl_WorkGroupID.x;
        pc.sys.partials.v[o] = partial[0].x;
        pc.sys.partials.v[o + 1u] = partial[0].y;
        pc.sys.partials.v[o + 2u] = partial[0].z;
        pc.sys.partials.v[o + 3u] = partial[0].w;
    }
}
