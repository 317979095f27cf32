// A moving (kinematic) obstacle on the GPU against the double-precision reference: one whole
// substep (density, forces, integrate) of particles thrown at a box and a circle that move,
// so the contact response has to work in the obstacles' frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include <glm/geometric.hpp>

#include "reference/sph_reference.hpp"
#include "slosh/simulation.hpp"

using namespace slosh;
namespace ref = slosh::reference::sph;

TEST_CASE("moving obstacles push particles as the reference says", "[kernels][sph][exchange]") {
    ParticleConfig pc;
    pc.domain = {1.0f, 0.7f};
    pc.h = 0.05f;
    pc.capacity = 512;
    pc.substeps = 1;
    pc.restitution = 0.3f;
    pc.friction = 0.2f;
    FluidType water;
    water.name = "water";
    water.stiffness = 100.0f;
    water.viscosity = 0.5f;
    pc.fluids = {water};
    Obstacle box, circle;
    box.min = {0.2f, 0.2f};
    box.max = {0.4f, 0.35f};
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.7f, 0.4f};
    circle.radius = 0.1f;
    pc.obstacles = {box, circle};
    SceneConfig scene;
    scene.name = "moving-obstacles";
    scene.particles = pc;
    scene.time.dt = 2e-3f;
    auto made = Simulation::create(scene, {.validation = true});
    REQUIRE(made);
    Simulation& sim = **made;

    // Particles scattered over the domain, many of them close to (or inside) where the
    // obstacles will be after they move, with velocities of up to 3 m/s.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> ux(0.02f, 0.98f), uy(0.02f, 0.68f), uv(-3.0f, 3.0f);
    std::vector<ParticleSpawn> spawns;
    for (int k = 0; k < 400; ++k) spawns.push_back({{ux(rng), uy(rng)}, {uv(rng), uv(rng)}, 0.6f, 0});
    sim.add_particles(spawns);
    sim.set_particle_export({{Attribute::Position, Attribute::Velocity, Attribute::Mass, Attribute::Fluid}, std::nullopt, 0});
    sim.advance(false);
    sim.finish();
    const ParticleExport before = *sim.particle_export();

    // Both obstacles jump to a new place and move: the box to the right and down, the circle up.
    const glm::vec2 box_v{1.5f, -0.5f}, circle_v{0.0f, 2.0f};
    Obstacle box2 = box, circle2 = circle;
    box2.min += glm::vec2(0.03f, -0.02f);
    box2.max += glm::vec2(0.03f, -0.02f);
    circle2.center += glm::vec2(0.0f, 0.04f);
    REQUIRE(sim.move_obstacle(0, box2, box_v));
    REQUIRE(sim.move_obstacle(1, circle2, circle_v));
    sim.advance(false);
    sim.finish();
    const ParticleExport& after = *sim.particle_export();
    REQUIRE(after.frame == before.frame + 1);
    REQUIRE(after.rows == before.rows);

    ParticleConfig moved = pc;
    moved.obstacles = {box2, circle2};
    ref::Particles p;
    for (std::size_t r = 0; r < before.rows; ++r)
        p.push(glm::dvec2(before.positions()[r]), glm::dvec2(before.velocities()[r]), double(before.masses()[r]),
               int(before.fluids()[r]));
    ref::density(moved, p);
    ref::forces(moved, p);
    ref::integrate(moved, glm::dvec2(pc.domain), p, double(scene.time.dt), {glm::dvec2(box_v), glm::dvec2(circle_v)});

    double worst_x = 0, worst_v = 0;
    int touched = 0;
    for (std::size_t r = 0; r < after.rows; ++r) {
        REQUIRE(after.ids()[r] == before.ids()[r]);   // same particles, same (slot) order
        worst_x = std::max(worst_x, glm::length(glm::dvec2(after.positions()[r]) - p.x[r]));
        worst_v = std::max(worst_v, glm::length(glm::dvec2(after.velocities()[r]) - p.v[r]));
        const double free_v = glm::length(glm::dvec2(before.velocities()[r]) + double(scene.time.dt) * p.a[r] - p.v[r]);
        touched += free_v > 1e-3;   // its velocity was changed by a contact
        // Outside both obstacles where they now are, by the skin.
        CHECK(ref::obstacle_distance(box2, p.x[r], nullptr) >= 0.1 * pc.h - 1e-6);
        CHECK(ref::obstacle_distance(circle2, p.x[r], nullptr) >= 0.1 * pc.h - 1e-6);
    }
    CHECK(touched >= 20);        // the jump put many particles against a moving surface
    CHECK(worst_x < 1e-5);       // metres, float positions of ~1 m
    CHECK(worst_v < 1e-3);       // m/s, as the fixed-obstacle integrate test
    CHECK(sim.validation_messages() == 0);
}
