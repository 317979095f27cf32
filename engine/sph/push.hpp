#pragma once
// Mirrors of kernels/sph_types.glsl and the SPH kernels' push constants.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>

namespace slosh::sph {

// std430 SphSystem: every buffer address and constant of the particle system.
struct SystemBlock {
    VkDeviceAddress pos, vel, acc, mass, fluid, density, pressure;
    VkDeviceAddress cell, sorted, cell_start, cell_count, block_sums, cursor;
    VkDeviceAddress fluids, solids, kill;
    float domain[2], gravity[2];
    float h, h2, poly6, grad_poly6;
    float lap_poly6, grad_spiky, lap_visc, skin;
    std::int32_t cells[2];
    std::uint32_t n_solids, n_kill;
    float interface_tension, restitution, friction, normal_threshold;
};
static_assert(offsetof(SystemBlock, domain) == 128 && sizeof(SystemBlock) == 208);

struct FluidBlock {   // std430 Fluid
    float rest_density, stiffness, viscosity, surface_tension;
    float interface_color, pad[3];
    float color[4];
};
static_assert(sizeof(FluidBlock) == 48);

struct SolidBlock {   // std430 Solid
    float shape[4];
    std::uint32_t kind, pad[3];
};
static_assert(sizeof(SolidBlock) == 32);

// std430 SphStats: the statistics one frame's substeps report (atomics), in the frame's
// status region of the particle system; killed_index[] follows.
struct SphStatsHeader {
    std::uint32_t max_speed;   // float bits of max |v| (non-negative floats order as uints)
    std::uint32_t max_accel;   // float bits of max |a|
    std::uint32_t killed;      // particles removed by kill zones (their indices follow)
    std::uint32_t pad;
};
static_assert(sizeof(SphStatsHeader) == 16);

// SPH_HEADER
struct SphPush {
    VkDeviceAddress status, system, stats;
    std::uint32_t count, tag;
    float dt;
    std::uint32_t extra;   // integrate: capacity of the kill list
};
static_assert(offsetof(SphPush, stats) == 16 && sizeof(SphPush) == 40);

struct ImportPush {
    SphPush s;
    VkDeviceAddress records;
};
static_assert(sizeof(ImportPush) == 48);

struct ScanPush {
    VkDeviceAddress src, dst, block_sums;
    std::uint32_t n, pad;
};
static_assert(sizeof(ScanPush) == 32);

// A particle as the host writes it (import) — Record in kernels/sph_import.comp.
struct ParticleRecord {
    float x[2], v[2];
    float m;
    std::uint32_t fluid, index, pad;
};
static_assert(sizeof(ParticleRecord) == 32);

}  // namespace slosh::sph
