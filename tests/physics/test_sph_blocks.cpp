// Blocks that overlap the level's solids (docs/scenes.md "blocks"): a block fills only around
// the obstacles, so every solver starts calm. Before, the particles placed inside a box were
// thrown out by the solid clamp in the first substep and wcsph and dfsph reported a blow-up at
// step 0 ("moved more than h in one substep") for a scene that validated.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "slosh/simulation.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

namespace {

// A 0.5 x 0.3 m block over a box standing on the floor and a circle inside it.
ParticleConfig overlapping(ParticleSolver solver) {
    ParticleConfig pc;
    pc.solver = solver;
    pc.domain = {1.0f, 0.6f};
    pc.h = 0.04f;
    pc.capacity = 1024;
    pc.fluids = {fluid("water", 1000, 1000, solver == ParticleSolver::Muller ? 4.0f : 0.0f)};
    if (solver != ParticleSolver::Muller) pc.friction = 0.0f;
    pc.blocks = {{{0.0f, 0.0f}, {0.5f, 0.3f}, 0, {0, 0}}};
    Obstacle box;
    box.min = {0.2f, 0.0f};
    box.max = {0.3f, 0.2f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.4f, 0.15f};
    circle.radius = 0.05f;
    pc.obstacles = {box, circle};
    return pc;
}

}  // namespace

TEST_CASE("a block over obstacles fills only around them and every solver starts calm", "[sph][physics]") {
    const ParticleSolver solver = GENERATE(ParticleSolver::Muller, ParticleSolver::Wcsph, ParticleSolver::Dfsph);
    INFO(particle_solver_name(solver));
    const ParticleConfig pc = overlapping(solver);
    // The lattice points of the block whose centres are at least s/2 from both solids (the box's
    // faces lie on the lattice's cell edges, so its neighbours sit exactly s/2 away and stay).
    const double s = pc.lattice();
    int expected = 0, lattice = 0;
    for (double y = s / 2; y < 0.3; y += s)
        for (double x = s / 2; x < 0.5; x += s) {
            ++lattice;
            bool clear = true;
            for (const Obstacle& o : pc.obstacles) clear = clear && distance(o, {x, y}) > 0.499 * s;
            expected += clear;
        }
    REQUIRE(lattice == 25 * 15);
    auto sim = start(scene_of(pc));
    const std::vector<P> initial = particles(*sim);
    CHECK(int(initial.size()) == expected);
    CHECK(lattice - expected > 60);   // the box's 50 and the circle's ~20 were left out
    double closest = 1e9;
    for (const P& p : initial)
        for (const Obstacle& o : pc.obstacles) closest = std::min(closest, distance(o, p.x));
    CHECK(closest > 0.499 * s);

    // Half a second: no report, nobody inside a solid, and no particle thrown: the peak speed
    // stays near the dam-break front's, 2 sqrt(g H) = 3.43 m/s for H = 0.3 m (Ritter 1892);
    // measured 3.09 (wcsph) to 3.50 m/s (dfsph), bound 1.25x Ritter's.
    double vmax = 0;
    int inside = 0;
    for (int f = 0; f < 30; ++f) {
        REQUIRE(sim->advance(false));
        for (const P& p : particles(*sim)) {
            vmax = std::max(vmax, glm::length(p.v));
            for (const Obstacle& o : pc.obstacles) inside += distance(o, p.x) < 0.0;
        }
    }
    INFO("peak speed " << vmax << " m/s");
    CHECK_FALSE(sim->blowup());
    CHECK(inside == 0);
    CHECK(vmax < 1.25 * 2.0 * std::sqrt(9.81 * 0.3));
    check_validation(*sim);
}
