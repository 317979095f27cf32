// Box-circle overlap and particle radii (engine/interact/geometry.cpp, docs/player.md "Overlap").
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "interact/geometry.hpp"
#include "slosh/player.hpp"

using namespace slosh;

namespace {

const Rect kBox{{1.0, 2.0}, {3.0, 5.0}};

double next_up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
double next_down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

}  // namespace

TEST_CASE("interact/particle radius: half the spacing at the lattice mass, area grows with mass", "[interact]") {
    const double s = 0.02, m_ref = 0.4;
    CHECK(particle_radius(0.4f, m_ref, s) == Approx(0.01).epsilon(1e-7));
    CHECK(particle_radius(1.6f, m_ref, s) == Approx(0.02).epsilon(1e-7));   // 4x the mass, 2x the radius
    CHECK(particle_radius(0.1f, m_ref, s) == Approx(0.005).epsilon(1e-7));
    CHECK(particle_radius(0.0f, m_ref, s) == 0.0);
    CHECK(particle_radius(-1.0f, m_ref, s) == 0.0);
    CHECK(particle_radius(std::numeric_limits<float>::quiet_NaN(), m_ref, s) == 0.0);
    CHECK(particle_radius(std::numeric_limits<float>::infinity(), m_ref, s) == 0.0);
}

TEST_CASE("interact/box-circle overlap: touching a face does not count, a hair closer does", "[interact]") {
    const double r = 0.5;
    // Right face at x = 3: centre exactly r away touches.
    CHECK_FALSE(box_overlaps_circle(kBox, {3.5, 3.0}, r));
    CHECK(box_overlaps_circle(kBox, {next_down(3.5), 3.0}, r));
    // Bottom face at y = 2.
    CHECK_FALSE(box_overlaps_circle(kBox, {2.0, 1.5}, r));
    CHECK(box_overlaps_circle(kBox, {2.0, next_up(1.5)}, r));
    // Left and top.
    CHECK_FALSE(box_overlaps_circle(kBox, {0.5, 3.0}, r));
    CHECK_FALSE(box_overlaps_circle(kBox, {2.0, 5.5}, r));
    CHECK(box_overlaps_circle(kBox, {0.5001, 3.0}, r));
}

TEST_CASE("interact/box-circle overlap at the corners is by distance to the corner, not by the bounding square", "[interact]") {
    // A 3-4-5 triangle from the corner (3, 5): the distance is exactly 5.
    const glm::dvec2 centre{3.0 + 3.0, 5.0 + 4.0};
    CHECK_FALSE(box_overlaps_circle(kBox, centre, 5.0));       // touching the corner
    CHECK(box_overlaps_circle(kBox, centre, next_up(5.0)));
    // Inside the circle's bounding square on both axes (3 < 4.9, 4 < 4.9) but 5 from the corner.
    CHECK_FALSE(box_overlaps_circle(kBox, centre, 4.9));
    // Lower-left corner (1, 2), a 3-4-5 triangle scaled by 1/8 (exact in binary).
    CHECK_FALSE(box_overlaps_circle(kBox, {1.0 - 0.375, 2.0 - 0.5}, 0.625));
    CHECK(box_overlaps_circle(kBox, {1.0 - 0.375, 2.0 - 0.5}, next_up(0.625)));
    // The same touching corner at tiny and huge scales (no under- or overflow in the squares).
    const Rect tiny{{0.0, 0.0}, {1e-300, 1e-300}};
    CHECK_FALSE(box_overlaps_circle(tiny, {1e-300 + 3e-301, 1e-300 + 4e-301}, 4e-301));
    CHECK(box_overlaps_circle(tiny, {1e-300 + 3e-301, 1e-300 + 4e-301}, 6e-301));
    const Rect huge{{0.0, 0.0}, {1e200, 1e200}};
    CHECK_FALSE(box_overlaps_circle(huge, {1e200 + 3e199, 1e200 + 4e199}, 4.9e199));
    CHECK(box_overlaps_circle(huge, {1e200 + 3e199, 1e200 + 4e199}, 5.1e199));
}

TEST_CASE("interact/box-circle overlap: inside, huge, tiny, zero", "[interact]") {
    CHECK(box_overlaps_circle(kBox, {2.0, 3.0}, 0.1));       // fully inside
    CHECK(box_overlaps_circle(kBox, {1.0, 2.0}, 1e-12));     // centre on the corner, any radius > 0
    CHECK(box_overlaps_circle(kBox, {2.0, 3.5}, 1e-300));    // tiny but inside
    CHECK(box_overlaps_circle(kBox, {2.0, 3.5}, 1e6));       // the box inside the circle
    CHECK(box_overlaps_circle(kBox, {-1e5, 3.0}, 1e6));      // a huge circle far away still reaches
    CHECK_FALSE(box_overlaps_circle(kBox, {3.0 + 1e-9, 3.0}, 1e-10));  // tiny, just outside
    CHECK_FALSE(box_overlaps_circle(kBox, {2.0, 3.0}, 0.0));  // radius 0 never overlaps, not even inside
    CHECK_FALSE(box_overlaps_circle(kBox, {2.0, 3.0}, -1.0));
}

TEST_CASE("interact/overlapped particles: ids in order, zero mass never, unknown fluid refused", "[interact]") {
    FluidSetup fluids;
    fluids.spacing = 0.02;
    fluids.lattice_mass = {0.4, 0.8};
    const Rect box{{0.0, 0.0}, {0.1, 0.1}};
    std::vector<ParticleRow> rows{
        {9, {0.05f, 0.05f}, {0.0f, 0.0f}, 0.4f, 0},   // inside
        {3, {0.105f, 0.05f}, {0.0f, 0.0f}, 0.4f, 0},  // r = 0.01, 0.005 from the face: overlaps
        {5, {0.12f, 0.05f}, {0.0f, 0.0f}, 0.4f, 0},   // 0.02 away: no
        {7, {0.05f, 0.05f}, {0.0f, 0.0f}, 0.0f, 1},   // zero mass inside: no
        {4, {0.115f, 0.05f}, {0.0f, 0.0f}, 3.2f, 1},  // fluid 1: r = 0.01 * sqrt(4) = 0.02, 0.015 away: yes
    };
    CHECK(overlapped_particles(box, rows, fluids) == std::vector<std::uint32_t>{3, 4, 9});
    rows.push_back({11, {0.05f, 0.05f}, {0.0f, 0.0f}, 0.4f, 2});
    CHECK_THROWS_AS(overlapped_particles(box, rows, fluids), std::invalid_argument);
}

TEST_CASE("interact/pushes out of circles and boxes are the shortest, and leave the shapes touching", "[interact]") {
    using interact::push_out_of_box;
    using interact::push_out_of_circle;
    // A box resting 0.1 into a circle from above: pushed straight up by 0.1.
    const Rect body{{-0.5, 0.9}, {0.5, 1.9}};
    const auto up = push_out_of_circle(body, {0.0, 0.0}, 1.0);
    REQUIRE(up);
    CHECK(up->offset.x == Approx(0.0).margin(1e-15));
    CHECK(up->offset.y == Approx(0.1).epsilon(1e-12));
    CHECK(up->normal.y == 1.0);
    // Circle centre inside the box: out along the shortest axis.
    const Rect wide{{-2.0, -0.2}, {2.0, 0.3}};
    const auto out = push_out_of_circle(wide, {0.0, 0.0}, 0.1);
    REQUIRE(out);
    CHECK(out->normal == glm::dvec2(0.0, 1.0));   // up clears it by 0.3, down needs 0.4
    CHECK(out->offset.y == Approx(0.3).epsilon(1e-12));
    CHECK_FALSE(box_overlaps_circle({wide.min + out->offset, wide.max + out->offset}, {0.0, 0.0}, 0.1));
    CHECK_FALSE(push_out_of_circle(body, {0.0, 0.0}, 0.9));
    // Boxes.
    const auto side = push_out_of_box({{0.0, 0.0}, {1.0, 1.0}}, {{0.9, -5.0}, {3.0, 5.0}});
    REQUIRE(side);
    CHECK(side->normal == glm::dvec2(-1.0, 0.0));
    CHECK(side->offset.x == Approx(-0.1).epsilon(1e-12));
    CHECK_FALSE(push_out_of_box({{0.0, 0.0}, {1.0, 1.0}}, {{1.0, 0.0}, {2.0, 1.0}}));  // touching
}
