// Shared by every kernel: buffers reached through device addresses, and the status
// word that reports the first pass to produce a non-finite value.
#extension GL_EXT_buffer_reference : require

layout(buffer_reference, std430, buffer_reference_align = 4) buffer Floats { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Uints { uint v[]; };
// The frame's status header, mirrored by engine/gpu/status.hpp StatusHeader.
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Status {
    uint first_tag;       // smallest pass tag that wrote a non-finite value (0xffffffff: none)
    uint count;           // how many values were non-finite
    uint unstable_tag;    // smallest pass tag that flagged an unstable step whose values are finite
    uint unstable_count;  // how many particles it flagged
    uint overflow_tag;    // smallest pass tag that found more neighbours than a list holds
    uint overflow_count;  // how many particles it found them for
    uint monitor_tag;     // smallest pass tag whose energy/speed monitor fired
    uint monitor_what;    // 1: mechanical energy above its budget, 2: peak speed above its bound
    uint monitor_value;   // float bits: the energy (J per m) or speed (m/s) measured
    uint monitor_bound;   // float bits: the bound it exceeded
    uint pad0, pad1;
};

// The advection kernels' plane maps (engine/grid/push.hpp kIdentityPlanes): plane p of a
// group of planes advected alike is plane (map >> 4p) & 15 of a buffer.
int group_plane(uint map, uint p) { return int((map >> (4u * p)) & 15u); }

// The first members of every grid kernel's push constants (mirrored by
// engine/grid/push.hpp GridHeader).
#define GRID_HEADER Uints solid; Status status; int W; int H; float h; uint tag;
