// The particle fluid as the engine runs it, through the public Simulation: identical frames
// and particles from the same scene, and the passes a particle scene records (derived from
// what is recorded, and the import pass only in frames that emit). Validation is on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "slosh/simulation.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

// --- determinism ------------------------------------------------------------------------------

TEST_CASE("the same particle scene gives identical frames and particles", "[sph][determinism]") {
    // A two-fluid dam (water with surface tension and oil, interface tension, a circle in the
    // way, adaptive substeps): every pass with a sum over neighbours and every atomic counter
    // is exercised. 12 frames: the flow is well under way (frames differ).
    ParticleConfig pc;
    pc.domain = {0.6f, 0.4f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.interface_tension = 0.5f;
    pc.fluids = {fluid("water", 1000, 600, 1.0f, 0.5f, 0.0f), fluid("oil", 800, 500, 2.0f, 0.0f, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.16f, 0.3f}, 0, {0, 0}}, {{0.16f, 0.0f}, {0.24f, 0.3f}, 1, {0, 0}}};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.45f, 0.08f};
    circle.radius = 0.04f;
    pc.obstacles = {circle};
    auto run = [&] {
        auto sim = start(scene_of(pc), false, 48);
        std::vector<std::vector<std::uint8_t>> frames;
        for (int f = 0; f < 12; ++f) sim->advance(true);
        while (auto img = sim->take_image(true)) frames.push_back(img->rgba);
        const ParticleSnapshot s = sim->particle_snapshot();
        check_validation(*sim);
        return std::make_pair(frames, s);
    };
    const auto [frames_a, snap_a] = run();
    const auto [frames_b, snap_b] = run();
    REQUIRE(frames_a.size() == 12);
    REQUIRE(frames_b.size() == 12);
    CHECK(frames_a == frames_b);
    CHECK(frames_a.front() != frames_a.back());   // the frames do change
    REQUIRE(snap_a.count == snap_b.count);
    REQUIRE(snap_a.rows.size() == snap_b.rows.size());
    CHECK(std::memcmp(snap_a.rows.data(), snap_b.rows.data(), snap_a.rows.size() * sizeof(float)) == 0);
}

// --- the passes a particle scene records ---------------------------------------------------

namespace {

std::vector<std::string> profiled_passes(const ParticleConfig& pc, int frames) {
    auto sim = start(scene_of(pc), /*profile=*/true, 16);
    for (int f = 0; f < frames; ++f) sim->advance(f == frames - 1);
    sim->finish();
    std::vector<std::string> names;
    for (const PassProfile& p : sim->profile().passes) names.push_back(p.name);
    INFO((sim->blowup() ? sim->blowup()->message() : std::string("no blow-up")));
    CHECK(sim->profile().frames == frames);
    check_validation(*sim);
    return names;
}

ParticleConfig small_tank() {
    ParticleConfig pc;
    pc.domain = {0.4f, 0.4f};
    pc.h = 0.04f;
    pc.capacity = 256;
    pc.substeps = 16;   // c dt / h = 14 m/s * (1/960 s) / 0.04 m = 0.36: inside the CFL rule
    pc.fluids = {fluid("water", 1000, 200, 4.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.2f, 0.1f}, 0, {0, 0}}};
    return pc;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

}  // namespace

TEST_CASE("a particle scene lists its step passes and records import only when emitting", "[sph][physics]") {
    using V = std::vector<std::string>;
    SceneConfig scene = scene_of(small_tank());
    auto sim = start(scene);
    // measure_energy: the energy monitor's start (first step only); check_energy: its check at
    // the end of every step (docs/stability.md).
    CHECK(sim->step_passes() == V{"import", "measure_energy", "bin", "prefix_sum", "scatter", "sort_cells", "density",
                                  "forces", "integrate", "check_energy"});
    check_validation(*sim);

    SECTION("blocks only: placed before the first frame, no import pass in any frame") {
        const V names = profiled_passes(small_tank(), 4);
        INFO("recorded:" << [&] { std::string s; for (auto& n : names) s += " " + n; return s; }());
        CHECK_FALSE(has(names, "import"));
        CHECK(has(names, "density"));
        CHECK(has(names, "forces"));
        CHECK(has(names, "integrate"));
        REQUIRE(names.size() >= 2);
        CHECK(names[names.size() - 2] == "render_liquid");   // the drawing, then its read-back
        CHECK(names.back() == "readback");
    }
    SECTION("a hose: every frame imports (the check above can fail)") {
        ParticleConfig pc = small_tank();
        Hose hose;
        hose.position = {0.3f, 0.3f};
        hose.rate = 600.0f;
        pc.hoses = {hose};
        const V names = profiled_passes(pc, 4);
        CHECK(has(names, "import"));
        CHECK(names.front() == "import");
    }
    SECTION("a burst after t = 0: import only in its frame, not before") {
        ParticleConfig pc = small_tank();
        Burst burst;
        burst.time = 1.0f;   // never reached in 4 frames
        burst.position = {0.3f, 0.3f};
        burst.count = 10;
        pc.bursts = {burst};
        CHECK_FALSE(has(profiled_passes(pc, 4), "import"));
    }
}

// step_passes() are exactly the names recorded (and profiled, and named in a blow-up), as for
// the grid.
TEST_CASE("every pass step_passes() names is recorded under that name", "[sph][physics]") {
    ParticleConfig pc = small_tank();
    Hose hose;
    hose.position = {0.3f, 0.3f};
    hose.rate = 600.0f;
    pc.hoses = {hose};
    const std::vector<std::string> names = profiled_passes(pc, 3);
    auto sim = start(scene_of(pc));
    std::vector<std::string> expected = sim->step_passes();
    expected.push_back("render_liquid");
    expected.push_back("readback");
    INFO("recorded:" << [&] { std::string s; for (auto& n : names) s += " " + n; return s; }());
    CHECK(names == expected);
    check_validation(*sim);
}

// The neighbour grid's prefix sum holds at most kMaxNeighbourCells cells: a scene that needs
// more is refused before anything is allocated (it used to run with wrong densities: 6,160 of
// 6,400 particles at density 0), and one just inside the limit finds every neighbour, wherever
// its particles sit in the domain.
TEST_CASE("a neighbour grid beyond the prefix sum's capacity is refused, one just inside is right", "[sph][passes]") {
    ParticleConfig pc;
    pc.h = 0.0005f;
    pc.spacing = 0.00025f;
    pc.capacity = 1024;
    pc.substeps = 1;
    pc.fluids = {test::fluid("water", 1000, 200, 0.001)};
    SECTION("1.6 x 0.8 m at h = 0.5 mm: 5.12 M cells, refused") {
        pc.domain = {1.6f, 0.8f};
        pc.blocks = {{{0.7f, 0.6f}, {0.705f, 0.605f}, 0, {0, 0}}};
        SceneConfig scene = test::scene_of(pc);
        scene.name = "fine";
        auto sim = Simulation::create(scene, {.validation = true});
        REQUIRE_FALSE(sim);
        INFO(sim.error());
        CHECK(sim.kind() == ErrorKind::BadScene);
        // validate() refuses it before the engine's own guard sees it.
        CHECK(sim.error().find("fine: particles.h: 0.0005 makes a neighbour grid of 3200 x 1600 = 5120000 cells") !=
              std::string::npos);
        CHECK(sim.error().find("allowed: at most 4194304") != std::string::npos);
    }
    SECTION("1 x 1 m at h = 0.5 mm: 4 M cells, a block high in the domain has its neighbours") {
        pc.domain = {1.0f, 1.0f};
        // 20 x 20 particles near the top right: cells far past the first 4096 scan blocks'
        // worth of rows that the old bug lost.
        pc.blocks = {{{0.9f, 0.9f}, {0.905f, 0.905f}, 0, {0, 0}}};
        auto sim = test::start(test::scene_of(pc, 1e-5f));
        sim->set_particle_export({{Attribute::Position, Attribute::Mass, Attribute::Density}, std::nullopt, 0});
        sim->advance(false);
        sim->finish();
        const ParticleExport& e = *sim->particle_export();
        REQUIRE(e.rows == 400);
        reference::sph::Particles p;
        for (std::size_t r = 0; r < e.rows; ++r) p.push(glm::dvec2(e.positions()[r]), {0.0, 0.0}, double(e.masses()[r]), 0);
        reference::sph::density(pc, p);
        double worst = 0;
        for (std::size_t r = 0; r < e.rows; ++r) worst = std::max(worst, std::abs(double(e.densities()[r]) - p.rho[r]) / 1000.0);
        CHECK(worst < 1e-4);   // float sums of ~13 neighbours of mass ~6e-5, relative to rho0
        test::check_validation(*sim);
    }
}
