// The memory rule (engine/frame/memory.hpp) on made-up devices: a scene whose total fits but
// whose largest buffer is beyond the device's largest single allocation
// (maxMemoryAllocationSize) is refused before anything is allocated, in one sentence naming the
// key, its value and the limit. And the real device reports its limit.
#include <catch2/catch.hpp>

#include <string>

#include "frame/memory.hpp"
#include "grid/grid_fluid.hpp"
#include "slosh/device.hpp"
#include "sph/particle_fluid.hpp"

using namespace slosh;

namespace {

constexpr std::uint64_t kGiB = 1024ull * 1024 * 1024;

DeviceInfo device(std::uint64_t memory, std::uint64_t largest) {
    DeviceInfo d;
    d.name = "tiny";
    d.device_local_bytes = memory;
    d.max_allocation_bytes = largest;
    return d;
}

GridConfig grid_of(int n, int layers) {
    GridConfig g;
    g.width = g.height = n;
    for (int k = 0; k < layers; ++k) g.layers.push_back({"l" + std::to_string(k), {1, 1, 1}, 0});
    return g;
}

}  // namespace

TEST_CASE("memory rule: a buffer beyond the device's largest allocation is refused, naming key, value and limit",
          "[unit][memory]") {
    const DeviceInfo d = device(8 * kGiB, kGiB);
    // 8192^2 with 8 layers: 6.25 GiB in all (within 80 % of 8 GiB), but the dye field's one
    // buffer holds 8 planes of 8194^2 floats, 2.00 GiB.
    const frame::MemoryNeed big = grid::GridFluid::memory_need(grid_of(8192, 8));
    CHECK(double(big.bytes) <= 0.8 * double(d.device_local_bytes));
    const auto refused = frame::memory_refusal(big, "big.json", d);
    REQUIRE(refused);
    CHECK(*refused ==
          "big.json: grid.size: 8192x8192 needs a single buffer of 2.00 GiB; allowed: at most 1.00 GiB per allocation on "
          "tiny (maxMemoryAllocationSize)");
    CHECK_FALSE(frame::memory_refusal(grid::GridFluid::memory_need(grid_of(4096, 1)), "small.json", d));
    CHECK_FALSE(frame::memory_refusal(big, "big.json", device(8 * kGiB, 0)));   // limit unknown: the total rule only

    // DFSPH's neighbour lists and cached gradients: 256 B per slot in one buffer.
    ParticleConfig p;
    p.domain = {1.0f, 1.0f};
    p.capacity = kMaxParticles;
    p.solver = ParticleSolver::Dfsph;
    p.fluids = {FluidType{}};
    const frame::MemoryNeed lists = sph::ParticleFluid::memory_need(p, p.domain);
    CHECK(lists.largest == std::size_t(kMaxParticles) * sph::kMaxNeighbours * 8);
    const auto refused_lists = frame::memory_refusal(lists, "dam.json", device(8 * kGiB, kGiB / 2));
    REQUIRE(refused_lists);
    CHECK(refused_lists->find("dam.json: particles.capacity: 4194304 needs a single buffer of 1.00 GiB") == 0);
    p.solver = ParticleSolver::Muller;   // no neighbour lists: its largest buffer is a vec2 column
    CHECK_FALSE(frame::memory_refusal(sph::ParticleFluid::memory_need(p, p.domain), "dam.json", device(8 * kGiB, kGiB / 2)));
}

// The grid's solver sweeps read their fields as texel buffers (kernels/pressure.comp): a dye
// stack of diffusing layers beyond the device's maxTexelBufferElements is refused up front.
TEST_CASE("memory rule: a field beyond the device's largest texel buffer is refused, naming key, value and limit",
          "[unit][memory]") {
    DeviceInfo d = device(8 * kGiB, kGiB);
    d.max_texel_buffer_elements = 1u << 22;   // 4,194,304 texels
    GridConfig g = grid_of(1024, 4);
    for (DyeLayer& l : g.layers) l.diffusion = 1e-4f;
    const frame::MemoryNeed need = grid::GridFluid::memory_need(g);
    CHECK(need.largest_texel_bytes == 4u * 1026u * 1026u * 4u);   // four layers of 1026^2 texels
    const auto refused = frame::memory_refusal(need, "dyes.json", d);
    REQUIRE(refused);
    CHECK(*refused == "dyes.json: grid.size: 1024x1024 needs a texel buffer of 4210704 texels for the solver passes; "
                      "allowed: at most 4194304 on tiny (maxTexelBufferElements)");
    for (DyeLayer& l : g.layers) l.diffusion = 0;   // dye that does not diffuse is never a texel buffer
    CHECK_FALSE(frame::memory_refusal(grid::GridFluid::memory_need(g), "dyes.json", d));
    d.max_texel_buffer_elements = 1u << 27;   // lavapipe's and most GPUs' limit
    CHECK_FALSE(frame::memory_refusal(need, "dyes.json", d));

    // dfsph's cached gradients: 32 entries of two texels per slot, 2^28 texels at the largest
    // capacity, twice lavapipe's limit; half the capacity fits.
    ParticleConfig p;
    p.domain = {1.0f, 1.0f};
    p.capacity = kMaxParticles;
    p.solver = ParticleSolver::Dfsph;
    p.fluids = {FluidType{}};
    const DeviceInfo big = [] {
        DeviceInfo b = device(64 * kGiB, 4 * kGiB);
        b.max_texel_buffer_elements = 1u << 27;
        return b;
    }();
    const auto refused_grads = frame::memory_refusal(sph::ParticleFluid::memory_need(p, p.domain), "dam.json", big);
    REQUIRE(refused_grads);
    CHECK(*refused_grads == "dam.json: particles.capacity: 4194304 needs a texel buffer of 268435456 texels for the "
                            "solver passes; allowed: at most 134217728 on tiny (maxTexelBufferElements)");
    p.capacity = kMaxParticles / 2;
    CHECK_FALSE(frame::memory_refusal(sph::ParticleFluid::memory_need(p, p.domain), "dam.json", big));
    p.capacity = kMaxParticles;
    p.solver = ParticleSolver::Muller;   // no neighbour lists, nothing read as texels
    CHECK(sph::ParticleFluid::memory_need(p, p.domain).largest_texel_bytes == 0);
}

TEST_CASE("memory rule: every usable device reports its largest allocation", "[unit][memory][gpu]") {
    const auto devices = list_devices();
    REQUIRE(devices);
    int usable = 0;
    for (const DeviceInfo& d : *devices) {
        if (!d.usable) continue;
        ++usable;
        INFO(d.name);
        CHECK(d.max_allocation_bytes >= kGiB);   // Vulkan 1.1 requires at least 2^30 bytes
        CHECK(d.max_texel_buffer_elements >= 65536);   // Vulkan's minimum
    }
    CHECK(usable >= 1);
}
