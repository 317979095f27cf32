// The stress corpus (issue 11): the example scenes pushed to the edges of what the scene
// rules allow, each run for a few frames. Every case must end one of two ways: refused when
// created with a message naming the key, or run with every frame either delivered bounded
// (finite, inside the domain, no faster than its sources and gravity can make it) or
// stopped as a blow-up that names the pass and the step. Never a crash, a hang, or a NaN in
// any output. Validation layers on throughout.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "slosh/scene.hpp"
#include "slosh/simulation.hpp"

using namespace slosh;

namespace {

struct Case {
    const char* scene;
    std::vector<std::string> set;
    const char* why;
    int frames = 12;
};

// The fastest anything may move without a report: the speed monitor's margin (3, or 6 in
// Müller's mode) times what the fastest source and a fall through the whole domain give (the
// monitor's rule, docs/stability.md).
double speed_bound(const SceneConfig& s) {
    double v_src = 0;
    if (s.particles) {
        for (const Hose& h : s.particles->hoses) v_src = std::max(v_src, double(h.speed));
        for (const Burst& b : s.particles->bursts)
            v_src = std::max(v_src, double(b.speed) + std::hypot(double(b.velocity.x), double(b.velocity.y)));
    }
    const glm::vec2 d = particle_domain(s);
    const double g = s.particles ? std::hypot(double(s.particles->gravity.x), double(s.particles->gravity.y)) : 0.0;
    const double margin = s.particles ? double(s.particles->speed_margin_in_effect()) : 3.0;
    return margin * std::sqrt(v_src * v_src + 2.0 * g * double(std::max(d.x, d.y)));
}

}  // namespace

TEST_CASE("stress: extreme but valid scenes run bounded or report a blow-up with pass and step", "[stress]") {
    const Case c = GENERATE(values<Case>({
        {"pool.json", {}, "the base case: a pool at rest"},
        {"pool.json", {"particles.fluids[0].viscosity=0"}, "no viscosity at all: the pool is not damped"},
        {"dam_break.json", {"time.dt=0.1", "time.frames=2"}, "a 0.1 s frame: the adaptive substeps hit the cap"},
        {"dam_break.json", {"particles.restitution=1", "particles.friction=0"}, "perfectly elastic, frictionless walls"},
        {"splash.json", {"particles.bursts[0].time=0", "particles.bursts[0].speed=20"}, "a burst at 20 m/s"},
        {"beaker.json", {"particles.interface_tension=1000"}, "a huge interface tension"},
        {"hose.json", {"particles.capacity=8"}, "a hose into a capacity of 8: emission refused"},
        {"dyes.json", {"grid.size=[32,32]", "grid.emitters[0].force=[10000,0]"}, "a grid force of 1e4"},
        {"dyes.json", {"grid.size=[32,32]", "grid.layers[0].diffusion=1", "grid.viscosity=1"}, "diffusion and viscosity of 1"},
        {"plume.json", {"grid.size=[16,16]", "grid.pressure_iterations=1"}, "one pressure iteration"},
        {"mixed.json", {"grid.size=[8,8]"}, "an 8 x 8 grid under the particles"},
        {"default.json", {"player.max_walk_speed=20", "player.walk_acceleration=1000", "player.absorb_rate=1e9",
                          "player.release_rate=1e9"}, "the sponge at the top of every range"},
        // The unstable-but-finite runs issue 11 found unreported, with the speed monitor at its
        // defaults (docs/stability.md): now reported or bounded.
        {"hose.json", {"particles.hoses[0].rate=448"}, "a hose 12 % over its lattice rate", 60},
        {"beaker.json", {"particles.fluids[0].stiffness=60000", "particles.fluids[1].stiffness=60000",
                         "particles.fluids[2].stiffness=60000", "particles.fluids[3].stiffness=60000"},
         "the beaker at 100x stiffness", 30},
        {"dam_break.json", {"particles.eos=linear", "particles.fluids[0].viscosity=0"},
         "the linear law, inviscid", 30},
        {"hose.json", {"particles.eos=tait"}, "the hose with the Tait law", 60},
        {"dam_break_wcsph.json", {"time.frames=30"}, "the weakly compressible solver, its monitor on by default", 30},
        {"dam_break_dfsph.json", {"time.frames=30"}, "the divergence-free solver, its monitor on by default", 30},
        {"dam_break_dfsph.json", {"particles.courant=2", "time.frames=30"}, "dfsph at the largest Courant number", 30},
        {"dam_break_dfsph.json", {"particles.substeps=1", "particles.iterations=1", "time.frames=30"},
         "dfsph at one substep per frame and one iteration per solve", 30},
        {"dam_pbf.json", {"time.frames=30"}, "position-based fluids, its monitor on by default", 30},
        {"dam_pbf.json", {"particles.courant=2", "time.frames=30"}, "pbf at the largest Courant number", 30},
        {"dam_pbf.json", {"particles.substeps=1", "particles.iterations=1", "time.frames=30"},
         "pbf at one substep per frame and one iteration", 30},
    }));
    INFO(c.scene << ": " << c.why);
    std::vector<std::string> set = c.set;
    set.push_back("render.size=[32,16]");
    auto scene = load_scene(std::filesystem::path(SLOSH_SOURCE_DIR) / "scenes" / c.scene, set);
    INFO(scene.error());
    REQUIRE(scene);   // each case is valid: extreme, not wrong
    const int frames = std::min(scene->time.frames, c.frames);
    auto created = Simulation::create(*scene, {.validation = true});
    INFO(created.error());
    REQUIRE(created);
    Simulation& sim = **created;
    const double bound = speed_bound(*scene);
    const glm::vec2 domain = particle_domain(*scene);
    int delivered = 0;
    for (int f = 0; f < frames; ++f) {
        if (!sim.advance(true)) break;
        while (sim.take_image(false)) ++delivered;
    }
    sim.finish();
    while (sim.take_image(true)) ++delivered;
    if (sim.blowup()) {
        const Blowup& b = *sim.blowup();
        INFO(b.message());
        std::fprintf(stderr, "stress: %s (%s): reported: %s\n", c.scene, c.why, b.message().c_str());
        CHECK_FALSE(b.pass.empty());
        CHECK(b.step >= 0);
        CHECK(b.message().find("'" + b.pass + "'") != std::string::npos);
        CHECK(delivered == b.frame);   // nothing from the blown-up frame on
    } else {
        CHECK(delivered == frames);
        if (scene->particles) {
            const ParticleSnapshot ps = sim.particle_snapshot();
            double vmax = 0;
            int outside = 0, nonfinite = 0;
            for (std::size_t i = 0; i < ps.count; ++i) {
                const float* r = &ps.rows[i * 8];
                for (int k = 0; k < 8; ++k) nonfinite += !std::isfinite(r[k]);
                outside += r[0] < 0 || r[1] < 0 || r[0] > domain.x || r[1] > domain.y;
                vmax = std::max(vmax, std::hypot(double(r[2]), double(r[3])));
            }
            INFO(ps.count << " particles, peak speed " << vmax << " m/s, bound " << bound);
            std::fprintf(stderr, "stress: %s (%s): bounded: %zu particles, peak %.3g m/s (bound %.3g)\n", c.scene, c.why,
                         std::size_t(ps.count), vmax, bound);
            CHECK(nonfinite == 0);
            CHECK(outside == 0);
            CHECK(vmax <= bound);
        }
        if (scene->grid) {
            const GridSnapshot g = sim.snapshot();
            int nonfinite = 0;
            for (const auto* field : {&g.u, &g.v, &g.pressure})
                for (float x : *field) nonfinite += !std::isfinite(x);
            for (const auto& layer : g.dye)
                for (float x : layer) nonfinite += !std::isfinite(x) || x < -1e-3f;
            CHECK(nonfinite == 0);
        }
        if (const Player* p = sim.player()) {
            const Rect box = p->box();
            CHECK(box.min.x >= -1e-6);
            CHECK(box.max.x <= double(domain.x) + 1e-6);
            CHECK(box.min.y >= -1e-6);
            CHECK(p->fullness() <= 1.0);
        }
    }
    for (const std::string& m : sim.validation_message_texts()) UNSCOPED_INFO(m);
    CHECK(sim.validation_messages() == 0);
}
