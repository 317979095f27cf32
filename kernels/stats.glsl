// Frame statistics (engine/stats/frame_stats.cpp): fixed-order reductions over one workgroup of
// 256 invocations. Every invocation calls them in uniform control flow; the tree pairs the
// same values on every run and device, so the statistics are deterministic.
shared float stats_partial[256];

float reduce_sum(float value) {
    uint t = gl_LocalInvocationID.x;
    stats_partial[t] = value;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) {
        if (t < s) stats_partial[t] += stats_partial[t + s];
        barrier();
    }
    float total = stats_partial[0];
    barrier();
    return total;
}

float reduce_max(float value) {
    uint t = gl_LocalInvocationID.x;
    stats_partial[t] = value;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) {
        if (t < s) stats_partial[t] = max(stats_partial[t], stats_partial[t + s]);
        barrier();
    }
    float total = stats_partial[0];
    barrier();
    return total;
}
