// Lattice rounding, defined once (engine/geometry/lattice.hpp): the scene's capacity check
// counts exactly the particles the emitter places.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>

#include "geometry/lattice.hpp"
#include "slosh/scene.hpp"
#include "sph/emission.hpp"

using namespace slosh;

TEST_CASE("lattice_points: floor(length / spacing + 1e-3), at least 1", "[scene][lattice]") {
    using geometry::lattice_points;
    CHECK(lattice_points(0.3, 0.015) == 20);           // 19.99999... in floating point
    CHECK(lattice_points(double(0.3f), double(0.015f)) == 20);
    CHECK(lattice_points(0.25, 0.02) == 12);           // 12.5: the lattice stays inside the edge
    CHECK(lattice_points(0.2, 0.02) == 10);
    CHECK(lattice_points(0.02 * 7 * (1 - 1e-4), 0.02) == 7);   // 6.9993: within 1e-3 below 7
    CHECK(lattice_points(0.02 * 6.998, 0.02) == 6);            // 6.998: not within 1e-3
    CHECK(lattice_points(0.001, 0.02) == 1);           // narrower than the spacing: one point
    CHECK(lattice_points(-1.0, 0.02) == 1);
    CHECK(lattice_points(1.0, 0.0) == geometry::kMaxLatticePoints);   // saturates, never overflows
    CHECK(lattice_points(std::nan(""), 0.02) == 1);
    CHECK(lattice_points(glm::dvec2(0.25, 0.1), 0.02) == 60);

    using geometry::nozzle_slots;
    CHECK(nozzle_slots(0.06, 0.015) == 4);
    CHECK(nozzle_slots(0.05, 0.02) == 3);              // 2.5 rounds away from zero
    CHECK(nozzle_slots(0.001, 0.02) == 1);
    CHECK(nozzle_slots(1e30, 1e-30) == geometry::kMaxLatticePoints);
}

TEST_CASE("the capacity check counts exactly the particles block_particles places", "[scene][lattice]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> corner(0.0f, 0.9f), side(0.001f, 0.5f), spacing(0.004f, 0.04f);
    for (int trial = 0; trial < 200; ++trial) {
        ParticleConfig p;
        p.domain = {2.0f, 2.0f};
        p.h = 0.04f;
        p.spacing = spacing(rng);
        p.fluids = {FluidType{}};
        for (int k = 0; k < 3; ++k) {
            Block b;
            b.min = {corner(rng), corner(rng)};
            b.max = b.min + glm::vec2(side(rng), side(rng));
            p.blocks.push_back(b);
        }
        // Sides that are whole multiples of the spacing, where float noise matters most.
        Block exact;
        exact.min = {0.1f, 0.1f};
        exact.max = exact.min + float(1 + trial % 17) * glm::vec2(p.spacing);
        p.blocks.push_back(exact);
        INFO("trial " << trial << ", spacing " << p.spacing);
        CHECK(block_particle_count(p) == std::int64_t(sph::block_particles(p).size()));
    }
}
