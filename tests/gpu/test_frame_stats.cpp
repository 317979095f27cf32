// Frame statistics (SimulationOptions::frame_stats): the GPU's per-frame reductions against
// the blocking snapshots of the same frame (the amount of every fluid and dye layer, the counts,
// the largest speeds), mass conservation bit for bit, determinism, and no wait of their own.
// Validation is on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/solid_mask.hpp"
#include "slosh/simulation.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

namespace {

// Both systems in a 1 m x 0.5 m domain: a 32 x 16 grid with two layers (one diffusing), a
// pushing emitter and a box; two particle fluids in blocks and (optionally) a hose of oil
// aimed at a kill zone along the right wall.
SceneConfig mixed_scene(bool hose) {
    SceneConfig scene;
    scene.name = "stats";
    GridConfig g;
    g.width = 32;
    g.height = 16;
    g.cell_size = 1.0f / 32.0f;
    g.pressure_iterations = 10;
    g.diffusion_iterations = 6;
    g.layers = {{"smoke", {0.8f, 0.8f, 0.8f}, 1e-4f}, {"ink", {0.9f, 0.2f, 0.3f}, 0.0f}};
    Obstacle box;
    box.min = {0.45f, 0.1f};
    box.max = {0.55f, 0.3f};
    g.obstacles = {box};
    Emitter e;
    e.position = {0.2f, 0.1f};
    e.radius = 0.05f;
    e.layer = 0;
    e.rate = 3.0f;
    e.force = {1.0f, 4.0f};
    g.emitters = {e};
    Splat s;
    s.position = {0.7f, 0.3f};
    s.radius = 0.06f;
    s.layer = 1;
    s.amount = 1.5f;
    s.velocity = {-0.5f, 0.0f};
    g.splats = {s};
    scene.grid = g;
    ParticleConfig p;
    p.domain = {1.0f, 0.5f};
    p.h = 0.04f;
    p.capacity = 600;
    p.fluids = {fluid("water", 1000, 400, 2.0f), fluid("oil", 800, 400, 3.0f, 0.0, 1.0)};
    p.blocks = {{{0.0f, 0.0f}, {0.2f, 0.16f}, 0, {0, 0}}, {{0.6f, 0.0f}, {0.8f, 0.12f}, 1, {0, 0}}};
    if (hose) {
        Hose h;
        h.position = {0.3f, 0.4f};
        h.direction = {1.0f, 0.0f};
        h.speed = 1.0f;
        h.rate = 300.0f;
        h.width = 0.04f;
        h.fluid = 1;
        p.hoses = {h};
        p.kill_zones = {{{0.9f, -0.1f}, {1.1f, 0.6f}}};
    }
    scene.particles = p;
    return scene;
}

// Float sums over a few hundred values in a fixed tree: within 1e-5 relative of the double sum.
bool close(double gpu, double cpu) { return std::abs(gpu - cpu) <= 1e-5 * std::abs(cpu) + 1e-7; }

}  // namespace

TEST_CASE("frame statistics: each frame's amounts, counts and speeds match its snapshots", "[stats][gpu]") {
    const SceneConfig scene = mixed_scene(true);
    auto sim = start_with_stats(scene);
    const std::vector<std::uint8_t> mask = geometry::solid_mask(*scene.grid);
    const int fluids = int(scene.particles->fluids.size()), layers = int(scene.grid->layers.size());
    bool moved = false;
    std::uint32_t first_alive = 0, last_alive = 0;
    for (int f = 0; f < 8; ++f) {
        INFO("frame " << f);
        REQUIRE(sim->advance(false));
        const int substeps = sim->particle_stats()->substeps;   // this frame's one step
        // The snapshots finish the frame: its statistics are harvested by then.
        const GridSnapshot g = sim->snapshot();
        const ParticleSnapshot p = sim->particle_snapshot();
        const std::optional<FrameStats> s = last_frame_stats(*sim);
        INFO((sim->blowup() ? sim->blowup()->message() : std::string("no blow-up")));
        REQUIRE(s);
        CHECK(s->frame == f);
        CHECK(s->steps == 1);
        CHECK(s->dt == Approx(scene.time.dt));
        CHECK(s->time == Approx((f + 1) * scene.time.dt));
        CHECK(s->substeps == substeps);
        CHECK(s->gpu_ms < 0);   // no timestamps without profile

        std::vector<double> mass(std::size_t(fluids), 0.0);
        std::vector<std::uint32_t> count(std::size_t(fluids), 0);
        double vmax = 0;
        for (std::size_t i = 0; i < p.count; ++i) {
            const float* r = &p.rows[8 * i];
            mass[std::size_t(r[5])] += r[4];
            ++count[std::size_t(r[5])];
            vmax = std::max(vmax, std::hypot(double(r[2]), double(r[3])));
        }
        CHECK(s->particles_alive == p.count);
        REQUIRE(s->fluid_mass.size() == std::size_t(fluids));
        for (int k = 0; k < fluids; ++k) {
            INFO("fluid " << k << ": GPU " << s->fluid_mass[std::size_t(k)] << ", snapshot " << mass[std::size_t(k)]);
            CHECK(close(s->fluid_mass[std::size_t(k)], mass[std::size_t(k)]));
            CHECK(s->fluid_particles[std::size_t(k)] == count[std::size_t(k)]);
        }
        CHECK(close(s->particle_max_speed, vmax));

        REQUIRE(s->dye_total.size() == std::size_t(layers));
        double gmax = 0;
        for (int l = 0; l < layers; ++l) {
            double total = 0;   // an integral: concentration x h^2 per cell (the exchange's unit)
            for (std::size_t c = 0; c < mask.size(); ++c)
                if (!mask[c]) total += g.dye[std::size_t(l)][c];
            total *= double(scene.grid->h()) * double(scene.grid->h());
            INFO("layer " << l << ": GPU " << s->dye_total[std::size_t(l)] << ", snapshot " << total);
            CHECK(close(s->dye_total[std::size_t(l)], total));
        }
        for (std::size_t c = 0; c < mask.size(); ++c)
            if (!mask[c]) gmax = std::max(gmax, std::hypot(double(g.u[c]), double(g.v[c])));
        CHECK(close(s->grid_max_speed, gmax));
        if (f == 0) first_alive = s->particles_alive;
        last_alive = s->particles_alive;
        moved = moved || gmax > 0;
    }
    CHECK(moved);                       // the grid's speed was compared where there is one
    CHECK(last_alive > first_alive);    // and the counts where the hose adds particles
    CHECK(!sim->take_frame_stats());
    check_validation(*sim);
}

TEST_CASE("frame statistics: closed particles keep their mass bit for bit, the hose adds, the drain removes",
          "[stats][gpu][physics]") {
    // Masses never change and particles keep their slots, so the fixed-order float sums of a
    // closed scene are the same number every frame (a conservation check with no tolerance).
    auto closed = start_with_stats(mixed_scene(false));
    for (int f = 0; f < 6; ++f) closed->advance(false);
    closed->finish();
    std::vector<FrameStats> c;
    while (auto s = closed->take_frame_stats()) c.push_back(*s);
    REQUIRE(c.size() == 6);
    for (const FrameStats& s : c) {
        CHECK(s.fluid_mass == c.front().fluid_mass);
        CHECK(s.particles_alive == c.front().particles_alive);
    }
    // The emitter adds smoke every step: the layer's total grows.
    CHECK(c.back().dye_total[0] > c.front().dye_total[0]);
    check_validation(*closed);

    // With the hose (oil, 300/s) the oil grows while no oil has reached the drain yet.
    auto open = start_with_stats(mixed_scene(true));
    for (int f = 0; f < 6; ++f) open->advance(false);
    open->finish();
    std::vector<FrameStats> o;
    while (auto s = open->take_frame_stats()) o.push_back(*s);
    REQUIRE(o.size() == 6);
    CHECK(o.back().fluid_particles[1] > o.front().fluid_particles[1]);
    CHECK(o.back().fluid_mass[1] > o.front().fluid_mass[1]);
    CHECK(o.back().fluid_mass[0] == o.front().fluid_mass[0]);   // the water is untouched
    check_validation(*open);
}

TEST_CASE("frame statistics: deterministic, no wait of their own, GPU time with profile, off by default",
          "[stats][gpu][determinism]") {
    const SceneConfig scene = mixed_scene(true);
    auto run = [&](bool profile) {
        auto sim = start_with_stats(scene, profile);
        const std::uint64_t submits = sim->blocking_submits();
        for (int f = 0; f < 6; ++f) sim->advance(f % 2 == 0);
        while (sim->take_image(true)) {}
        sim->finish();
        // One fence wait per frame and no blocking submission: the statistics ride in the
        // frame's own command buffer and readback memory.
        CHECK(sim->fence_waits() == 6);
        CHECK(sim->blocking_submits() == submits);
        std::vector<FrameStats> all;
        while (auto s = sim->take_frame_stats()) all.push_back(*s);
        check_validation(*sim);
        return all;
    };
    const std::vector<FrameStats> a = run(false), b = run(true);
    REQUIRE(a.size() == 6);
    REQUIRE(b.size() == 6);
    for (std::size_t f = 0; f < a.size(); ++f) {
        INFO("frame " << f);
        CHECK(a[f].frame == int(f));
        CHECK(a[f].fluid_mass == b[f].fluid_mass);
        CHECK(a[f].fluid_particles == b[f].fluid_particles);
        CHECK(a[f].dye_total == b[f].dye_total);
        CHECK(a[f].particle_max_speed == b[f].particle_max_speed);
        CHECK(a[f].grid_max_speed == b[f].grid_max_speed);
        CHECK(a[f].substeps == b[f].substeps);
        CHECK(a[f].gpu_ms < 0);
        CHECK(b[f].gpu_ms > 0);
    }

    auto plain = start(scene);
    plain->advance(false);
    plain->finish();
    CHECK(!plain->take_frame_stats());
    check_validation(*plain);
}

// Simulation::set_time_refinement (the blow-up policy "halve_dt", docs/stability.md): one
// halving from the start is exactly the scene with time.dt / 2 and twice the steps per frame
// (fixed particle substeps: each step keeps its count, so the substeps halve too), bit for bit;
// halving mid-run keeps the frames' length and doubles the adaptive substeps per frame.
TEST_CASE("time refinement: one halving is the scene at dt / 2 with twice the steps, bit for bit", "[stats][gpu]") {
    SceneConfig a = mixed_scene(true);
    a.particles->substeps = 8;
    SceneConfig b = a;
    b.time.dt = a.time.dt / 2;
    b.time.steps_per_frame = 2 * a.time.steps_per_frame;
    auto refined = start_with_stats(a);
    auto halved = start_with_stats(b);
    refined->set_time_refinement(1);
    CHECK(refined->time_refinement() == 1);
    for (int f = 0; f < 6; ++f) {
        REQUIRE(refined->advance(true));
        REQUIRE(halved->advance(true));
    }
    for (int f = 0; f < 6; ++f) {
        INFO("frame " << f);
        const auto x = refined->take_image(true), y = halved->take_image(true);
        REQUIRE(x);
        REQUIRE(y);
        CHECK(x->rgba == y->rgba);
        const auto sx = refined->take_frame_stats(), sy = halved->take_frame_stats();
        REQUIRE(sx);
        REQUIRE(sy);
        CHECK(sx->steps == 2);
        CHECK(sx->substeps == 16);
        CHECK(sx->dt == sy->dt);
        CHECK(sx->time == sy->time);
    }
    const ParticleSnapshot px = refined->particle_snapshot(), py = halved->particle_snapshot();
    REQUIRE(px.rows.size() == py.rows.size());
    CHECK(px.rows == py.rows);
    CHECK(refined->snapshot().u == halved->snapshot().u);
    CHECK(refined->time() == halved->time());
    CHECK(refined->validation_messages() == 0);
    CHECK(halved->validation_messages() == 0);
}

TEST_CASE("time refinement: halving mid-run keeps the frame's length and doubles the adaptive substeps", "[stats][gpu]") {
    const SceneConfig scene = mixed_scene(false);   // adaptive substeps
    auto plain = start_with_stats(scene);
    auto refined = start_with_stats(scene);
    const double frame = double(scene.time.dt) * scene.time.steps_per_frame;
    for (int f = 0; f < 6; ++f) {
        if (f == 3) refined->set_time_refinement(2);
        REQUIRE(plain->advance(false));
        REQUIRE(refined->advance(false));
    }
    plain->finish();
    refined->finish();
    CHECK(refined->time() == Approx(6 * frame).epsilon(1e-12));
    CHECK(refined->time() == Approx(plain->time()).epsilon(1e-12));
    for (int f = 0; f < 6; ++f) {
        INFO("frame " << f);
        const auto p = plain->take_frame_stats(), r = refined->take_frame_stats();
        REQUIRE(p);
        REQUIRE(r);
        CHECK(r->time == Approx(p->time).epsilon(1e-12));
        if (f < 3) {
            CHECK(r->steps == p->steps);
            CHECK(r->substeps == p->substeps);
        } else {
            CHECK(r->steps == 4 * p->steps);
            CHECK(r->dt == Approx(p->dt / 4).epsilon(1e-12));
            // Four times as many substeps, give or take what the (slightly different) speeds do.
            CHECK(double(r->substeps) / double(p->substeps) == Approx(4.0).epsilon(0.25));
        }
    }
    CHECK(refined->validation_messages() == 0);
}

// On the MAC layout the grid's planes hold faces (u(i,j) the east face of cell (i,j), v(i,j)
// its north face): the peak speed is that of the cell-centred means, over the interior fluid
// cells, against the same from each frame's snapshot.
TEST_CASE("on the MAC layout the frame statistics' peak speed is the cell-centred speed", "[stats][gpu][mac]") {
    SceneConfig scene = mixed_scene(false);
    scene.particles.reset();
    GridConfig& g = *scene.grid;
    g.layout = GridLayout::Mac;
    auto sim = start_with_stats(scene);
    const std::vector<std::uint8_t> mask = geometry::solid_mask(g);
    const int stride = g.width + 2;
    bool moved = false, differs = false;
    for (int f = 0; f < 6; ++f) {
        INFO("frame " << f);
        REQUIRE(sim->advance(false));
        const GridSnapshot snap = sim->snapshot();
        const std::optional<FrameStats> s = last_frame_stats(*sim);
        REQUIRE(s);
        double vmax = 0, vmax_faces = 0;
        for (int j = 1; j <= g.height; ++j)
            for (int i = 1; i <= g.width; ++i) {
                const std::size_t c = std::size_t(i + stride * j);
                if (mask[c]) continue;
                const double u = 0.5 * (double(snap.u[c - 1]) + snap.u[c]), v = 0.5 * (double(snap.v[c - std::size_t(stride)]) + snap.v[c]);
                vmax = std::max(vmax, std::hypot(u, v));
                vmax_faces = std::max(vmax_faces, std::hypot(double(snap.u[c]), double(snap.v[c])));
            }
        INFO("GPU " << s->grid_max_speed << ", cell-centred " << vmax << ", a cell's own faces " << vmax_faces);
        CHECK(close(s->grid_max_speed, vmax));
        moved = moved || vmax > 0;
        differs = differs || !close(vmax_faces, vmax);
    }
    CHECK(moved);
    CHECK(differs);   // the faces' own |(u, v)| would not pass: the test tells the two apart
    check_validation(*sim);
}
