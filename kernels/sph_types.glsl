// SPH types (docs/kernels.md, "Particle fluid"): the particle buffers and the system block,
// mirrored by engine/sph/push.hpp. Include before the push constant block, which starts with
// SPH_HEADER; include sph.glsl after it.

layout(buffer_reference, std430, buffer_reference_align = 8) buffer Vec2s { vec2 v[]; };

struct Fluid {
    float rest_density, stiffness, viscosity, surface_tension;
    float interface_color, pad0, pad1, pad2;
    vec4 color;   // linear RGB
};
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Fluids { Fluid f[]; };

#include "geometry.glsl"
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Boxes { vec4 b[]; };

// Everything about the particle system that does not change per dispatch (engine/sph/push.hpp).
layout(buffer_reference, std430, buffer_reference_align = 16) buffer SphSystem {
    Vec2s pos; Vec2s vel; Vec2s acc;
    Floats mass; Uints fluid; Floats density; Floats pressure;
    Uints cell; Uints sorted; Uints cell_start; Uints cell_count; Uints block_sums; Uints cursor;
    Uints id;        // per slot: the particle's stable id (0xffffffff: free slot)
    Uints slot_of;   // per id index (id & 0xffffff): the slot that holds it
    Fluids fluids; Solids solids; Boxes kill;
    vec2 domain; vec2 gravity;
    float h, h2, poly6, grad_poly6;     // support, h^2, 4/(pi h^8), -24/(pi h^8)
    float lap_poly6, grad_spiky, lap_visc, skin;   // -48/(pi h^8), -30/(pi h^5), 40/(pi h^5), 0.1 h
    ivec2 cells; uint n_solids; uint n_kill;
    float interface_tension, restitution, friction, normal_threshold;
};

// One frame's statistics (engine/sph/push.hpp SphStatsHeader), in the frame's status region.
layout(buffer_reference, std430, buffer_reference_align = 4) buffer SphStats {
    uint max_speed;   // float bits of max |v| (non-negative floats order as uints)
    uint max_accel;   // float bits of max |a|
    uint killed;      // slots freed by kill zones and removals (their indices follow)
    uint pad0;
    uint killed_index[];
};

const uint NO_PARTICLE = 0xffffffffu;
const uint ID_INDEX_MASK = 0x00ffffffu;

#define SPH_HEADER Status status; SphSystem sys; SphStats stats; uint count; uint tag; float dt; uint extra;

