// Shared by every kernel: buffers reached through device addresses, and the status
// word that reports the first pass to produce a non-finite value.
#extension GL_EXT_buffer_reference : require

layout(buffer_reference, std430, buffer_reference_align = 4) buffer Floats { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Uints { uint v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Status {
    uint first_tag;   // smallest pass tag that wrote a non-finite value (0xffffffff: none)
    uint count;       // how many values were non-finite
    uint max_speed;   // SPH: float bits of max |v| this frame (non-negative floats order as uints)
    uint max_accel;   // SPH: float bits of max |a|
    uint killed;      // SPH: particles removed by kill zones this frame (their indices follow)
    uint unstable_tag;    // smallest pass tag that moved a particle more than h in a substep
    uint unstable_count;  // how many particle moves did
    uint pad0;
    uint killed_index[];
};

// The first members of every grid kernel's push constants (mirrored by
// engine/grid/push.hpp GridHeader).
#define GRID_HEADER Uints solid; Status status; int W; int H; float h; uint tag;
