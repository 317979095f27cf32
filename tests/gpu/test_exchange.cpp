// Live export and import (slosh/exchange.hpp) through the public Simulation, on lavapipe with
// validation on: round trips of written attributes, removal and slot reuse with stale ids
// rejected, additions, region exports, impulses, moving obstacles, grid dye taken and
// deposited exactly, determinism, and no wait on the GPU added by any of it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstring>
#include <set>

#include <glm/geometric.hpp>

#include "slosh/simulation.hpp"

using namespace slosh;

namespace {

const std::vector<Attribute> kAll{Attribute::Position, Attribute::Velocity, Attribute::Acceleration, Attribute::Mass,
                                  Attribute::Fluid, Attribute::Density, Attribute::Pressure};

FluidType water(const char* name = "water", float rho0 = 1000.0f) {
    FluidType f;
    f.name = name;
    f.rest_density = rho0;
    f.stiffness = 200.0f;
    f.viscosity = 4.0f;
    return f;
}

// A 0.4 m tank with a 0.2 x 0.1 m block of water (50 particles at h = 0.04), 16 substeps.
SceneConfig tank(glm::vec2 gravity = {0.0f, -9.81f}) {
    ParticleConfig pc;
    pc.domain = {0.4f, 0.4f};
    pc.h = 0.04f;
    pc.capacity = 256;
    pc.substeps = 16;
    pc.gravity = gravity;
    pc.fluids = {water(), water("brine", 1200.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.2f, 0.1f}, 0, {0, 0}}};
    SceneConfig s;
    s.name = "exchange";
    s.particles = pc;
    s.render.width = s.render.height = 16;
    return s;
}

std::unique_ptr<Simulation> start(const SceneConfig& scene) {
    auto r = Simulation::create(scene, {.validation = true});
    if (!r) FAIL("cannot create the simulation: " << r.error());
    return std::move(r.value());
}

void check_validation(Simulation& sim) {
    for (const std::string& m : sim.validation_message_texts()) UNSCOPED_INFO(m);
    CHECK(sim.validation_messages() == 0);
}

// Advances one frame and returns the newest export (after prepare(): the point game logic
// reads it); the first frames advance until there is one.
const ParticleExport& frame(Simulation& sim) {
    do {
        if (!sim.advance(false)) FAIL("the simulation stopped: " << (sim.blowup() ? sim.blowup()->message() : "?"));
        sim.prepare();
    } while (!sim.particle_export());
    return *sim.particle_export();
}

std::map<ParticleId, std::size_t> rows_by_id(const ParticleExport& e) {
    std::map<ParticleId, std::size_t> m;
    for (std::size_t r = 0; r < e.rows; ++r) m[e.ids()[r]] = r;
    return m;
}

}  // namespace

TEST_CASE("an export lags by the frames in flight and carries every attribute asked for", "[exchange]") {
    auto sim = start(tank());
    sim->set_particle_export({kAll, std::nullopt, 0});
    CHECK(sim->particle_export() == nullptr);   // nothing exported yet
    sim->advance(false);
    sim->prepare();
    CHECK(sim->particle_export() == nullptr);   // frame 0 is still in flight
    for (int n = 1; n < 6; ++n) {
        const ParticleExport& e = frame(*sim);
        // After advance() has recorded frame n and prepare() has retired what frame n + 1 waits
        // for, the newest export is frame n + 1 - k.
        CHECK(e.frame == n + 1 - Simulation::frames_in_flight());
        REQUIRE(e.rows == 50);
        for (Attribute a : kAll) CHECK(e.has(a));
        CHECK(e.has(Attribute::Id));
        CHECK(e.bytes() == 50u * (1 + 2 + 2 + 2 + 1 + 1 + 1 + 1) * 4);
    }
    // The rows are the live particles, ids distinct, each at the block's lattice mass.
    const ParticleExport& e = *sim->particle_export();
    std::set<ParticleId> ids(e.ids().begin(), e.ids().end());
    CHECK(ids.size() == 50);
    CHECK_FALSE(ids.count(kNoParticle));
    for (std::size_t r = 0; r < e.rows; ++r) {
        CHECK(e.masses()[r] > 0.0f);
        CHECK(e.fluids()[r] == 0u);
        CHECK(e.densities()[r] > 0.0f);
    }
    check_validation(*sim);
}

TEST_CASE("an attribute written through import reads back exactly through export k frames later", "[exchange]") {
    auto sim = start(tank({0.0f, 0.0f}));   // no gravity: a lone particle at rest stays put
    sim->set_particle_export({{Attribute::Position, Attribute::Velocity, Attribute::Mass, Attribute::Fluid}, std::nullopt, 0});
    frame(*sim);
    frame(*sim);
    const ParticleExport e0 = *sim->particle_export();
    // Edit the block's first particle: mass and fluid; and add a lone particle far from the
    // others, at rest, whose position must then stay exactly where it was written.
    const ParticleId target = e0.ids()[0];
    const ParticleEdit edit{target, kSetMass | kSetFluid, {}, {}, 0.123456789f, 1};
    sim->edit_particles(std::span(&edit, 1));
    const ParticleSpawn lone{{0.3125f, 0.34375f}, {0.0f, 0.0f}, 0.25f, 1};
    const std::vector<ParticleId> added = sim->add_particles(std::span(&lone, 1));
    REQUIRE(added.size() == 1);
    REQUIRE(added[0] != kNoParticle);
    const int applied = sim->frames_submitted();   // the edits land at the start of this frame
    const ParticleExport* seen = nullptr;
    for (int k = 0; k < 4 && !(seen && seen->frame >= applied); ++k) seen = &frame(*sim);
    REQUIRE(seen->frame == applied);
    CHECK(sim->frames_submitted() - 1 - seen->frame == Simulation::frames_in_flight() - 1);
    const auto rows = rows_by_id(*seen);
    REQUIRE(rows.count(target));
    REQUIRE(rows.count(added[0]));
    const std::size_t t = rows.at(target), l = rows.at(added[0]);
    CHECK(seen->masses()[t] == 0.123456789f);   // bit for bit
    CHECK(seen->fluids()[t] == 1u);
    CHECK(seen->positions()[l] == lone.position);
    CHECK(seen->velocities()[l] == lone.velocity);
    CHECK(seen->masses()[l] == lone.mass);
    CHECK(seen->fluids()[l] == 1u);
    CHECK(seen->rows == 51);
    check_validation(*sim);
}

TEST_CASE("a removed particle is gone, its slot is reused under a new id, its old id is rejected", "[exchange]") {
    auto sim = start(tank());
    sim->set_particle_export({{Attribute::Mass}, std::nullopt, 0});
    const ParticleExport e0 = frame(*sim);
    const ParticleId victim = e0.ids()[7];
    sim->remove_particles(std::span(&victim, 1));
    // Wait until the removal's frame has retired: its slot is free only then.
    const int removed_in = sim->frames_submitted();
    while (sim->particle_export()->frame < removed_in) frame(*sim);
    CHECK(sim->particle_export()->rows == 49);
    CHECK_FALSE(rows_by_id(*sim->particle_export()).count(victim));
    // An edit through the stale id is rejected, and reported with the edit.
    const ParticleEdit stale{victim, kSetMass, {}, {}, 1.0f, 0};
    sim->edit_particles(std::span(&stale, 1));
    // The next particle added takes the freed slot (lowest free first): the same index, a new
    // generation, so the old id still names nothing.
    sim->prepare();
    const ParticleSpawn p{{0.3f, 0.3f}, {0.0f, 0.0f}, 0.2f, 0};
    const ParticleId reborn = sim->add_particles(std::span(&p, 1)).at(0);
    CHECK((reborn & 0xffffffu) == (victim & 0xffffffu));
    CHECK(reborn != victim);
    const int in = sim->frames_submitted();
    while (sim->particle_export()->frame < in) frame(*sim);
    const auto rows = rows_by_id(*sim->particle_export());
    CHECK(rows.count(reborn));
    CHECK_FALSE(rows.count(victim));
    CHECK(sim->particle_export()->rows == 50);
    const std::vector<Rejection> rejected = sim->take_particle_rejections();
    REQUIRE(rejected.size() == 1);
    CHECK(rejected[0].edit.id == victim);
    CHECK(rejected[0].frame == in);
    CHECK(sim->take_particle_rejections().empty());   // reported once
    CHECK(sim->particle_stats()->alive == 50);
    check_validation(*sim);
}

TEST_CASE("a region export holds exactly the live particles inside it, by id, up to max_rows", "[exchange]") {
    auto sim = start(tank());
    sim->set_particle_export({{Attribute::Position}, std::nullopt, 0});
    frame(*sim);
    const ParticleExport all = frame(*sim);
    const Box box{{0.05f, 0.0f}, {0.12f, 0.06f}};
    sim->set_particle_export({{Attribute::Position}, box, 0});
    // The region export of frame f against the full export of the same frame: record both
    // and compare once the region one is harvested (a frame later the particles moved: use
    // the frame's own full export, taken in a second simulation run identically).
    auto twin = start(tank());
    twin->set_particle_export({{Attribute::Position}, std::nullopt, 0});
    frame(*twin);
    frame(*twin);
    const ParticleExport* region = nullptr;
    const ParticleExport* full = nullptr;
    for (int k = 0; k < 3; ++k) {
        region = &frame(*sim);
        full = &frame(*twin);
    }
    REQUIRE(region->frame == full->frame);
    std::vector<ParticleId> inside;
    for (std::size_t r = 0; r < full->rows; ++r)
        if (box.contains(full->positions()[r])) inside.push_back(full->ids()[r]);
    std::sort(inside.begin(), inside.end());
    REQUIRE_FALSE(inside.empty());
    CHECK(inside.size() < all.rows);
    CHECK(std::vector<ParticleId>(region->ids().begin(), region->ids().end()) == inside);
    CHECK_FALSE(region->truncated);
    CHECK(region->bytes() == inside.size() * 3 * 4);
    for (std::size_t r = 0; r < region->rows; ++r) CHECK(box.contains(region->positions()[r]));

    sim->set_particle_export({{Attribute::Position}, box, 2});
    for (int k = 0; k < 3; ++k) frame(*sim);
    CHECK(sim->particle_export()->rows == 2);
    CHECK(sim->particle_export()->truncated);
    check_validation(*sim);
    check_validation(*twin);
}

TEST_CASE("export and import add no wait on the GPU beyond the frame pipeline's own", "[exchange]") {
    auto sim = start(tank());
    sim->set_particle_export({kAll, std::nullopt, 0});
    for (int n = 0; n < 3; ++n) frame(*sim);
    const std::uint64_t submits = sim->blocking_submits(), fences = sim->fence_waits();
    const int frames = 12;
    for (int n = 0; n < frames; ++n) {
        const ParticleExport& e = *sim->particle_export();
        // Game logic: nudge every particle, move mass around, add one and remove one.
        std::vector<ParticleEdit> edits;
        for (std::size_t r = 0; r < e.rows; r += 3)
            edits.push_back({e.ids()[r], kSetVelocity | kSetMass, {}, e.velocities()[r] * 0.99f, e.masses()[r] * 0.999f, 0});
        sim->edit_particles(edits);
        sim->push_particles({0.1f, 0.05f}, 0.05f, {0.01f, 0.0f});
        const ParticleSpawn p{{0.3f, 0.3f}, {0.0f, 0.0f}, 0.2f, 0};
        sim->add_particles(std::span(&p, 1));
        const ParticleId last = e.ids()[e.rows - 1];
        sim->remove_particles(std::span(&last, 1));
        frame(*sim);
    }
    // No blocking submission at all, and exactly one fence wait per frame that retired.
    CHECK(sim->blocking_submits() == submits);
    CHECK(sim->fence_waits() - fences == std::uint64_t(frames));
    check_validation(*sim);
}

TEST_CASE("the same exchange calls give the same exports", "[exchange][determinism]") {
    auto run = [] {
        auto sim = start(tank());
        sim->set_particle_export({kAll, std::nullopt, 0});
        std::vector<std::vector<float>> out;
        for (int n = 0; n < 8; ++n) {
            const ParticleExport& e = frame(*sim);
            std::vector<float> row(e.positions().size() * 2);
            std::memcpy(row.data(), e.positions().data(), row.size() * 4);
            out.push_back(row);
            if (n % 2 == 0) {
                const ParticleSpawn p{{0.3f, 0.2f + 0.01f * float(n)}, {0.0f, 0.0f}, 0.2f, 0};
                sim->add_particles(std::span(&p, 1));
                const ParticleId id = e.ids()[std::size_t(n)];
                sim->remove_particles(std::span(&id, 1));
            }
        }
        return out;
    };
    CHECK(run() == run());
}

TEST_CASE("an impulse changes exactly the velocities within its radius", "[exchange]") {
    // Particles 0.05 m apart with h = 0.04 m and no gravity: no two interact (the impulse
    // moves them at most 0.2 m/s / 60 = 3.3 mm in the frame), nothing moves them but the
    // impulse, so each velocity must be exactly dv (1 - r/R)^2 inside R and 0 outside.
    SceneConfig scene = tank({0.0f, 0.0f});
    scene.particles->blocks.clear();
    auto sim = start(scene);
    std::vector<ParticleSpawn> lattice;
    for (int j = 1; j <= 7; ++j)
        for (int i = 1; i <= 7; ++i) lattice.push_back({{0.05f * float(i), 0.05f * float(j)}, {0.0f, 0.0f}, 0.3f, 0});
    const std::vector<ParticleId> ids = sim->add_particles(lattice);
    sim->set_particle_export({{Attribute::Position, Attribute::Velocity}, std::nullopt, 0});
    frame(*sim);
    const glm::vec2 c{0.2f, 0.2f}, dv{0.2f, -0.1f};
    const float radius = 0.11f;
    sim->push_particles(c, radius, dv);
    const int applied = sim->frames_submitted();
    while (sim->particle_export()->frame < applied) frame(*sim);
    const ParticleExport& e = *sim->particle_export();
    REQUIRE(e.rows == 49);
    const auto rows = rows_by_id(e);
    int pushed = 0;
    for (std::size_t k = 0; k < ids.size(); ++k) {
        const std::size_t r = rows.at(ids[k]);
        const double d = glm::length(glm::dvec2(lattice[k].position) - glm::dvec2(c));
        const double w = d < radius ? (1.0 - d / radius) * (1.0 - d / radius) : 0.0;
        CHECK(std::abs(double(e.velocities()[r].x) - w * dv.x) < 1e-7);   // float of a 0.2 m/s value
        CHECK(std::abs(double(e.velocities()[r].y) - w * dv.y) < 1e-7);
        pushed += w > 0;
    }
    CHECK(pushed == 13);   // the lattice points within 0.11 m (2.2 spacings) of (0.2, 0.2)
    check_validation(*sim);
}

TEST_CASE("a moving obstacle carries the particles it sweeps along", "[exchange]") {
    SceneConfig scene = tank();
    Obstacle paddle;
    paddle.min = {0.30f, 0.0f};
    paddle.max = {0.34f, 0.08f};
    scene.particles->obstacles = {paddle};
    auto sim = start(scene);
    sim->set_particle_export({{Attribute::Position, Attribute::Velocity}, std::nullopt, 0});
    frame(*sim);
    // The paddle moves left at 0.5 m/s through the block for 12 frames (0.1 m).
    const float speed = 0.5f, dt = scene.time.dt;
    Obstacle moved = paddle;
    CHECK_FALSE(sim->move_obstacle(1, moved, {0.0f, 0.0f}));   // no such obstacle
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    CHECK_FALSE(sim->move_obstacle(0, circle, {0.0f, 0.0f}));  // a box stays a box
    for (int n = 0; n < 12; ++n) {
        moved.min.x -= speed * dt;
        moved.max.x -= speed * dt;
        REQUIRE(sim->move_obstacle(0, moved, {-speed, 0.0f}));
        frame(*sim);
    }
    for (int n = 0; n < 3; ++n) {
        REQUIRE(sim->move_obstacle(0, moved, {0.0f, 0.0f}));
        frame(*sim);
    }
    sim->finish();
    const ParticleSnapshot snap = sim->particle_snapshot();
    // No particle inside the paddle where it ended, and the block's right edge was pushed left
    // of where the paddle's face ended (the water keeps clear of it by the skin).
    double right = 0;
    for (std::size_t r = 0; r < snap.count; ++r) {
        const glm::vec2 x{snap.rows[r * 8], snap.rows[r * 8 + 1]};
        CHECK_FALSE((x.x > moved.min.x && x.x < moved.max.x && x.y < moved.max.y));
        if (x.y < moved.max.y) right = std::max(right, double(x.x));
    }
    CHECK(right < double(moved.min.x) + 1e-6);
    check_validation(*sim);
}

TEST_CASE("grid dye taken and deposited through the exchange is conserved exactly", "[exchange][grid]") {
    SceneConfig scene;
    scene.name = "dye-exchange";
    GridConfig g;
    g.width = g.height = 24;
    g.layers = {{"smoke", {1, 1, 1}, 0.0f}, {"steam", {1, 0, 0}, 0.0f}};
    Splat s;
    s.position = {0.5f, 0.5f};
    s.radius = 0.15f;
    s.layer = 0;
    s.amount = 2.0f;
    g.splats = {s};
    scene.grid = g;
    scene.render.width = scene.render.height = 16;
    auto sim = std::move(Simulation::create(scene, {.validation = true}).value());
    auto total = [&](int layer) {
        const GridSnapshot snap = sim->snapshot();
        double t = 0;
        for (float v : snap.dye[std::size_t(layer)]) t += v;
        return t * double(g.h()) * double(g.h());   // integrals: concentration x m^2
    };
    sim->advance(false);
    const double start = total(0);
    REQUIRE(start > 1.0 / (24.0 * 24.0));
    // Take a lot from the centre (more than it holds: the report says what it held), and
    // deposit into the other layer elsewhere.
    const Box centre{{0.4f, 0.4f}, {0.6f, 0.6f}};
    const std::uint64_t ticket = sim->take_dye(0, centre, 1e6);
    REQUIRE(ticket != 0);
    CHECK(sim->take_dye(5, centre, 1.0) == 0);                          // no such layer
    CHECK(sim->take_dye(0, {{2.0f, 2.0f}, {3.0f, 3.0f}}, 1.0) == 0);   // no cell there
    const double deposit = sim->deposit_dye(1, {{0.1f, 0.1f}, {0.2f, 0.3f}}, 0.0075);
    CHECK(deposit <= 0.0075);
    CHECK(deposit > 0.0075 * (1 - 1e-6));   // the float per cell, rounded down
    CHECK(sim->deposit_dye(1, {{0.1f, 0.1f}, {0.2f, 0.3f}}, -1.0) == 0.0);
    sim->advance(false);
    const double after = total(0), deposited = total(1);   // finishes the frame
    const std::vector<DyeTake> reports = sim->take_dye_reports();
    REQUIRE(reports.size() == 1);
    CHECK(reports[0].ticket == ticket);
    CHECK(reports[0].requested == 1e6);
    // What the report says left the grid did leave it (float sums of a few hundred cells).
    CHECK(std::abs((start - after) - reports[0].taken) < 1e-5 * start);
    CHECK(reports[0].taken > 0.3 * start);   // the centre held a good part of the splat
    CHECK(std::abs(deposited - deposit) < 1e-6 * deposit);
    check_validation(*sim);
}
