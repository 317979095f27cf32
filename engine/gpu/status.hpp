#pragma once
// The C++ mirror of kernels/common.glsl `Status`: the words every pass of a frame reports a
// blow-up into. One header per frame, at the start of the frame's status buffer; each
// system's own words (statistics, lists) follow it in regions the frame pipeline lays out.
#include <cstddef>
#include <cstdint>

namespace slosh::gpu {

// The tag no pass has: "nothing was reported".
inline constexpr std::uint32_t kNoTag = 0xffffffffu;

struct StatusHeader {
    std::uint32_t first_tag = kNoTag;      // smallest pass tag that wrote a non-finite value
    std::uint32_t count = 0;               // how many values were non-finite
    std::uint32_t unstable_tag = kNoTag;   // smallest pass tag that flagged an unstable step
    std::uint32_t unstable_count = 0;      // how many particles it flagged
    std::uint32_t overflow_tag = kNoTag;   // smallest pass tag that overflowed a neighbour list
    std::uint32_t overflow_count = 0;      // how many particles' lists overflowed
    std::uint32_t monitor_tag = kNoTag;    // smallest pass tag whose energy/speed monitor fired
    std::uint32_t monitor_what = 0;        // 1: energy above its budget, 2: speed above its bound
    std::uint32_t monitor_value = 0;       // float bits of what was measured
    std::uint32_t monitor_bound = 0;       // float bits of the bound
    std::uint32_t pad[2] = {};

    bool non_finite() const { return first_tag != kNoTag; }
    bool unstable() const { return unstable_tag != kNoTag; }
    bool overflow() const { return overflow_tag != kNoTag; }
    bool monitored() const { return monitor_tag != kNoTag; }
};
static_assert(sizeof(StatusHeader) == 48);
static_assert(offsetof(StatusHeader, first_tag) == 0 && offsetof(StatusHeader, count) == 4 &&
              offsetof(StatusHeader, unstable_tag) == 8 && offsetof(StatusHeader, unstable_count) == 12 &&
              offsetof(StatusHeader, overflow_tag) == 16 && offsetof(StatusHeader, monitor_tag) == 24 &&
              offsetof(StatusHeader, monitor_bound) == 36);

// Regions after the header start on this alignment (std430 vec4 alignment).
inline constexpr std::size_t kStatusAlign = 16;

}  // namespace slosh::gpu
