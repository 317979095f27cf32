// Position-based fluids (particles.solver "pbf") against physics through the public
// Simulation, at the steps PBF is for (1-2 substeps per 1/60 s frame): a pool at rest, the
// default step rule, a dam break against dfsph and experiment, two rest densities in one tank,
// particles whose mass the game changes through the exchange API, the sponge absorbing,
// imported particles, a blow-up reported, and determinism (docs/accuracy.md "PBF").
// Small systems: lavapipe runs ~60 us per dispatch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include <glm/geometric.hpp>

#include "slosh/scene.hpp"
#include "slosh/simulation.hpp"
#include "sph/kernels.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

namespace {

// 20 x 12 = 240 particles, 0.24 m deep in a 0.4 m tank, h = 0.04, inviscid, free slip.
ParticleConfig pbf_pool(int substeps, int iterations = 4) {
    ParticleConfig pc;
    pc.solver = ParticleSolver::Pbf;
    pc.domain = {0.4f, 0.4f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.friction = 0.0f;
    pc.substeps = substeps;
    pc.iterations = iterations;
    FluidType water;
    water.name = "water";
    water.viscosity = 0.0f;
    pc.fluids = {water};
    pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.24f}, 0, {0, 0}}};
    return pc;
}

struct Density {
    double mean = 0, worst = 0, compression = 0, peak = 0, top = 0;
    int interior = 0;
};

// |rho/rho0 - 1| over the particles deeper than h below the highest one, per fluid's rest
// density; the mean compression max(rho/rho0 - 1, 0) over all; the peak speed.
Density density_error(const std::vector<P>& ps, const ParticleConfig& pc) {
    Density d;
    for (const P& p : ps) d.top = std::max(d.top, p.x.y);
    double sum = 0, comp = 0;
    for (const P& p : ps) {
        d.peak = std::max(d.peak, glm::length(p.v));
        const double e = p.rho / double(pc.fluids[std::size_t(p.fluid)].rest_density) - 1.0;
        comp += std::max(e, 0.0);
        if (p.x.y > d.top - double(pc.h)) continue;
        sum += std::abs(e);
        d.worst = std::max(d.worst, std::abs(e));
        ++d.interior;
    }
    d.mean = d.interior ? sum / d.interior : 0.0;
    d.compression = ps.empty() ? 0.0 : comp / double(ps.size());
    return d;
}

struct PoolRun {
    Density end;
    double mean_avg = 0, peak_late = 0;
    int substeps = 0;
    bool blowup = false;
    std::string message;
};

// Runs `pc` for `frames` 1/60 s frames: the density error at the end, its mean over the last
// 30 frames (every 10th), the peak speed over the last second, whether the monitor reported.
PoolRun run_pool(const ParticleConfig& pc, int frames = 120) {
    auto sim = start(scene_of(pc));
    PoolRun r;
    int samples = 0;
    for (int f = 1; f <= frames; ++f) {
        if (!sim->advance(false)) break;
        r.substeps = std::max(r.substeps, sim->particle_stats()->substeps);
        if (f > frames - 60 && f % 10 == 0) {
            const Density d = density_error(particles(*sim), pc);
            r.peak_late = std::max(r.peak_late, d.peak);
            if (f > frames - 30) {
                r.mean_avg += d.mean;
                ++samples;
            }
        }
    }
    sim->finish();
    r.blowup = bool(sim->blowup());
    if (r.blowup) r.message = sim->blowup()->message();
    r.end = density_error(particles(*sim), pc);
    r.mean_avg = samples ? r.mean_avg / samples : 1.0;
    check_validation(*sim);
    return r;
}

}  // namespace

// The issue's claim: 1-2 substeps per 1/60 s frame (dt 16.7 / 8.3 ms, Courant numbers
// sqrt(g D) dt / s = 1.28 / 0.64). PBF's error follows the same law as dfsph's, ~ c / (n^2 K)
// for n substeps per frame and K iterations, c ~ 0.5 in this 0.24 m pool. Measured (llvmpipe,
// 2026-12-16) after 2 s, mean / max |rho/rho0 - 1| of the particles deeper than h:
//   1 substep:  K 8 5.8 / 15.7 %, K 16 2.5 / 7.6 %;  2 substeps: K 4 3.1 / 10.0 %, K 8 1.45 / 4.3 %
// with peak speeds <= 0.18 m/s over the last second. Bounds ~1.2-1.3x those, calm (peak speed
// < 0.25 m/s), the surface where it was (> 0.21 m), the monitor silent. Four pools: ~11 s, [slow].
TEST_CASE("a pbf pool at rest at 1 and 2 substeps per frame stays calm near its rest density", "[sph][physics][pbf][slow]") {
    const auto [substeps, iterations, mean_bound, max_bound] =
        GENERATE(table<int, int, double, double>({{1, 8, 0.07, 0.2}, {1, 16, 0.03, 0.1}, {2, 4, 0.04, 0.13}, {2, 8, 0.018, 0.06}}));
    const PoolRun r = run_pool(pbf_pool(substeps, iterations));
    INFO(substeps << " substeps per frame, K " << iterations << ": " << r.end.interior
                  << " interior particles, mean |rho/rho0 - 1| " << r.end.mean << " (last 0.5 s: " << r.mean_avg
                  << "), max " << r.end.worst << ", mean compression " << r.end.compression << ", peak speed "
                  << r.end.peak << " m/s (last 1 s: " << r.peak_late << "), surface " << r.end.top << " m " << r.message);
    REQUIRE(r.end.interior > 150);
    CHECK(r.substeps == substeps);
    CHECK_FALSE(r.blowup);
    CHECK(r.end.mean <= mean_bound);
    CHECK(r.mean_avg <= mean_bound);
    CHECK(r.end.worst <= max_bound);
    CHECK(r.end.peak < 0.25);
    CHECK(r.peak_late < 0.25);
    CHECK(r.end.top > 0.21);
}

// Below the iterations one substep per frame needs (K 4), the pool is not held: the run is
// stopped and reported (which pass, which step), never a crash or a NaN frame. Measured:
// "pass 'update_velocity' moved 8 particle(s) more than the kernel radius h ... at step 6".
TEST_CASE("a pbf pool at 1 substep per frame with 4 iterations is reported, not crashed", "[sph][physics][pbf]") {
    const PoolRun r = run_pool(pbf_pool(1, 4), 60);
    INFO("1 substep per frame, K 4: blow-up " << r.blowup << ": " << r.message);
    CHECK(r.blowup);
    CHECK(r.message.find("pass '") != std::string::npos);
    CHECK(r.message.find("step") != std::string::npos);
}

// The default step rule (C = 1 on sqrt(g D) and |v|max, K = 4): 2 substeps per frame here,
// 3.1 % (bound 4 %).
TEST_CASE("a pbf pool with the default step rule takes 2 substeps per frame within 4 % of its rest density",
          "[sph][physics][pbf]") {
    const PoolRun r = run_pool(pbf_pool(0));
    INFO("adaptive: " << r.substeps << " substeps per frame, mean |rho/rho0 - 1| " << r.end.mean << ", max "
                      << r.end.worst << ", peak speed " << r.end.peak << " m/s " << r.message);
    CHECK(r.substeps == 2);
    CHECK_FALSE(r.blowup);
    CHECK(r.end.mean <= 0.04);
    CHECK(r.end.peak < 0.25);
}

// The 800-particle dam at h = 0.04 of the dfsph test (column a x 2a, a = 0.4 m, free slip,
// inviscid), 24 frames at the default step rule. Measured (llvmpipe, 2026-12-16): Z 1.46 /
// 2.55 / 3.21 at T = 1 / 2 / 2.5 (dfsph at its default 1.49 / 2.57 / 3.24) at 3.2 substeps per
// frame, mean compression 1.6 %, the mechanical energy never above its first frame's. Bounds:
// Z(2) within 5 % of Koshizuka & Oka's MPS (2.654) and ahead of Martin & Moyce's experiment
// (2.292) by less than 15 %, as the converging solvers are at this resolution; at most 4
// substeps per frame; mean compression <= 2.5 %; the energy never above frame 1's by 0.1 %.
TEST_CASE("a pbf dam break's front is within 5 % of MPS at 3 substeps per frame, its energy only falling",
          "[sph][physics][pbf]") {
    ParticleConfig pc;
    pc.solver = ParticleSolver::Pbf;
    pc.domain = {1.6f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 1024;
    pc.friction = 0.0f;
    FluidType w;
    w.name = "water";
    w.viscosity = 0.0f;
    pc.fluids = {w};
    pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.8f}, 0, {0, 0}}};
    auto sim = start(scene_of(pc));
    const double a = 0.4, scale = std::sqrt(2.0 * 9.81 / a);
    std::vector<double> T{0.0}, Z{1.0};
    long substeps = 0;
    double comp = 0, peak = 0, e0 = 0, emax = 0;
    long samples = 0;
    for (int f = 1; f <= 24; ++f) {
        if (!sim->advance(false)) FAIL("frame " << f << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
        substeps += sim->particle_stats()->substeps;
        double x = 0, e = 0;
        const std::vector<P> ps = particles(*sim);
        for (const P& p : ps) {
            x = std::max(x, p.x.x);
            comp += std::max(p.rho / 1000.0 - 1.0, 0.0);
            ++samples;
            peak = std::max(peak, glm::length(p.v));
            e += 0.5 * p.m * glm::dot(p.v, p.v) + p.m * 9.81 * p.x.y;
        }
        if (f == 1) e0 = e;
        emax = std::max(emax, e);
        T.push_back(double(f) / 60.0 * scale);
        Z.push_back(x / a);
    }
    check_validation(*sim);
    auto at = [&](double t) {
        for (std::size_t k = 1; k < T.size(); ++k)
            if (T[k] >= t) return Z[k - 1] + (Z[k] - Z[k - 1]) * (t - T[k - 1]) / (T[k] - T[k - 1]);
        return Z.back();
    };
    INFO("pbf dam: Z(1) " << at(1.0) << ", Z(2) " << at(2.0) << ", Z(2.5) " << at(2.5) << ", " << double(substeps) / 24.0
                          << " substeps/frame, mean compression " << comp / double(samples) << ", peak " << peak
                          << " m/s, energy max / frame 1 " << emax / e0);
    CHECK_FALSE(sim->blowup());
    CHECK(std::abs(at(2.0) / 2.654 - 1.0) < 0.05);
    CHECK(at(2.0) > 2.292);
    CHECK(at(2.0) < 1.15 * 2.292);
    CHECK(double(substeps) / 24.0 <= 4.0);
    CHECK(comp / double(samples) <= 0.025);
    CHECK(emax <= 1.001 * e0);
}

// Two rest densities, 1000 and 2500 kg/m^2, side by side (a two-fluid dam break) for 1.5 s at
// the default step rule, as the dfsph test. Measured: mean compression light 1.1 %, heavy
// 1.7 %, interior mean |rho/rho0 - 1| 1.7 %, the heavy fluid's mean height 0.049 m against
// the light one's 0.145 m. Bounds: no blow-up, every particle finite, each fluid's mean
// compression <= 2.5 %, the interior's mean error <= 3 %, the heavy fluid below the light.
TEST_CASE("pbf with two rest densities stratifies without blowing up, each near its own rest density",
          "[sph][physics][pbf]") {
    ParticleConfig pc = pbf_pool(0);
    FluidType heavy;
    heavy.name = "heavy";
    heavy.rest_density = 2500.0f;
    heavy.viscosity = 0.0f;
    pc.fluids.push_back(heavy);
    pc.blocks = {{{0.0f, 0.0f}, {0.2f, 0.2f}, 0, {0, 0}}, {{0.2f, 0.0f}, {0.4f, 0.2f}, 1, {0, 0}}};
    auto sim = start(scene_of(pc));
    int substeps = 0;
    for (int f = 0; f < 90; ++f) {
        REQUIRE(sim->advance(false));
        substeps = std::max(substeps, sim->particle_stats()->substeps);
    }
    sim->finish();
    const std::vector<P> ps = particles(*sim);
    REQUIRE(ps.size() == 200);
    std::map<int, std::vector<P>> by_fluid;
    for (const P& p : ps) {
        REQUIRE(finite(p));
        by_fluid[p.fluid].push_back(p);
    }
    const Density all = density_error(ps, pc);
    double y[2] = {0, 0}, comp[2] = {0, 0};
    for (int f = 0; f < 2; ++f) {
        for (const P& p : by_fluid[f]) {
            y[f] += p.x.y;
            comp[f] += std::max(p.rho / double(pc.fluids[std::size_t(f)].rest_density) - 1.0, 0.0);
        }
        y[f] /= double(by_fluid[f].size());
        comp[f] /= double(by_fluid[f].size());
    }
    INFO("after 1.5 s at up to " << substeps << " substeps per frame: mean height light " << y[0] << " m, heavy " << y[1]
                                 << " m; mean compression light " << comp[0] << ", heavy " << comp[1]
                                 << "; interior mean |rho/rho0 - 1| " << all.mean << ", peak speed " << all.peak);
    CHECK_FALSE(sim->blowup());
    CHECK(comp[0] <= 0.025);
    CHECK(comp[1] <= 0.025);
    CHECK(all.mean <= 0.03);
    CHECK(y[1] < y[0]);
    check_validation(*sim);
}

// The dfsph test's thinning (the sponge's in-place mass changes through the exchange API): 30 %
// of the settled pool's particles set to 40-100 % of the lattice mass, then ten per frame lose
// 2 % more for 1 s. The rest volume and the inverse mass w = 1/m follow the mass. Measured:
// masses 0.37-1 of the lattice's, interior mean |rho/rho0 - 1| 2.6 %, mean compression 1.9 %,
// peak speed 0.07 m/s after 0.5 s more. Bounds: no blow-up, finite, the edits landed, mean
// error <= 4 %, mean compression <= 3 %, peak speed < 0.25 m/s.
TEST_CASE("pbf stays bounded while the game thins particles through the exchange", "[sph][physics][pbf][exchange]") {
    const ParticleConfig pc = pbf_pool(0);
    auto sim = start(scene_of(pc));
    sim->set_particle_export({{Attribute::Mass}, std::nullopt, 0});
    const float m0 = float(sph::lattice_mass(pc, 0));
    std::uint32_t seed = 12345;
    auto next = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
    for (int frame = 1; frame <= 90; ++frame) {
        if (!sim->advance(false)) FAIL("frame " << frame << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
        sim->prepare();
        const ParticleExport* e = sim->particle_export();
        if (frame < 30 || !e) continue;
        std::vector<ParticleEdit> edits;
        if (frame == 30) {
            for (std::size_t r = 0; r < e->rows; ++r)
                if (next() % 10 < 3) edits.push_back({e->ids()[r], kSetMass, {}, {}, m0 * (0.4f + 0.6f * float(next() % 1000) / 999.0f), 0});
        } else {
            for (int k = 0; k < 10; ++k) {
                const std::size_t r = next() % e->rows;
                edits.push_back({e->ids()[r], kSetMass, {}, {}, e->masses()[r] * 0.98f, 0});
            }
        }
        sim->edit_particles(edits);
    }
    for (int f = 0; f < 30; ++f)
        if (!sim->advance(false)) FAIL("settling frame " << f << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
    sim->finish();
    const std::vector<P> ps = particles(*sim);
    REQUIRE(ps.size() == 240);
    for (const P& p : ps) REQUIRE(finite(p));
    double lo = 1e30, hi = 0;
    for (const P& p : ps) lo = std::min(lo, p.m), hi = std::max(hi, p.m);
    const Density d = density_error(ps, pc);
    INFO("masses " << lo / m0 << " .. " << hi / m0 << " of the lattice mass; interior mean |rho/rho0 - 1| " << d.mean
                   << ", mean compression " << d.compression << ", peak speed " << d.peak << " m/s, surface " << d.top << " m");
    CHECK(lo < 0.45 * m0);
    CHECK(hi <= m0 * 1.0001f);
    CHECK_FALSE(sim->blowup());
    CHECK(d.mean <= 0.04);
    CHECK(d.compression <= 0.03);
    CHECK(d.peak < 0.25);
    check_validation(*sim);
}

// Particles the game adds (sph_import: rest volume m / rho0, theta 1): a 6 x 4 patch dropped
// 5 cm onto the settled pool, then 1.5 s. Measured: all 264 live, interior mean |rho/rho0 - 1|
// 3.5 %, max 11 %, mean compression 2.8 %, peak speed 0.14 m/s. Bounds: no blow-up, finite,
// mean error <= 5 %, mean compression <= 4 %, peak speed < 0.3 m/s.
TEST_CASE("particles added to a pbf pool through the exchange splash in and settle", "[sph][physics][pbf][exchange]") {
    ParticleConfig pc = pbf_pool(0);
    auto sim = start(scene_of(pc));
    for (int f = 0; f < 30; ++f) REQUIRE(sim->advance(false));
    // A 6 x 4 patch of the lattice mass dropped 5 cm above the surface, at rest.
    const float s = pc.lattice(), m0 = float(sph::lattice_mass(pc, 0));
    std::vector<ParticleSpawn> add;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 6; ++i) add.push_back({{0.15f + s * (float(i) + 0.5f), 0.29f + s * (float(j) + 0.5f)}, {0, 0}, m0, 0});
    const std::vector<ParticleId> ids = sim->add_particles(add);
    REQUIRE(ids.size() == add.size());
    for (ParticleId id : ids) CHECK(id != kNoParticle);
    for (int f = 0; f < 90; ++f)
        if (!sim->advance(false)) FAIL("frame " << f << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
    sim->finish();
    const std::vector<P> ps = particles(*sim);
    REQUIRE(ps.size() == 264);
    for (const P& p : ps) REQUIRE(finite(p));
    const Density d = density_error(ps, pc);
    INFO("imported 24: interior mean |rho/rho0 - 1| " << d.mean << ", max " << d.worst << ", mean compression "
                                                      << d.compression << ", peak " << d.peak << " m/s, surface " << d.top);
    CHECK_FALSE(sim->blowup());
    CHECK(d.mean <= 0.05);
    CHECK(d.compression <= 0.04);
    CHECK(d.peak < 0.3);
    check_validation(*sim);
}

// Determinism (docs/architecture.md): the lists follow the sorted cell order, every sum runs in
// list order, no float atomics; the reorder moves particles between slots.
TEST_CASE("a pbf scene runs byte-identically twice", "[sph][pbf]") {
    ParticleConfig pc = pbf_pool(0);
    pc.blocks[0].velocity = {0.3f, 0.0f};
    pc.reorder_every = 4;
    auto run = [&] {
        auto sim = start(scene_of(pc));
        for (int f = 0; f < 20; ++f) REQUIRE(sim->advance(false));
        sim->finish();
        check_validation(*sim);
        return sim->particle_snapshot();
    };
    const ParticleSnapshot a = run(), b = run();
    REQUIRE(a.count == 240);
    REQUIRE(a.count == b.count);
    REQUIRE(a.rows.size() == b.rows.size());
    CHECK(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(a.rows[0])) == 0);
}

// The sponge (docs/player.md) in a pbf pool, the dfsph test's scene: absorbs (removes) and
// releases (imports) particles for 300 frames in cycles of 100 while it moves. Before the
// moving boundary's work was counted in apply_corrections the monitor reported this run at
// frame 34 (energy 0.8 % over its bound). Measured: 4.8 kg absorbed, 0.8 kg released, mass
// conserved exactly (held + world), worst mean compression 4.4 %. Bounds: >= 2 kg absorbed,
// world + held within 1e-5 of the start, mean compression <= 6 %, no blow-up.
TEST_CASE("the sponge absorbs from a pbf pool, conserving water, without blowing up", "[sph][physics][pbf][player]") {
    const char* json = R"({
      "name": "pbf sponge", "time": { "dt": 0.016666666666666666, "frames": 300 },
      "grid": { "size": [32, 16], "cell_size": 0.03125,
                "layers": [ { "name": "ink", "color": [1, 0, 0], "diffusion": 1e-5 } ] },
      "particles": {
        "solver": "pbf", "h": 0.04, "capacity": 512,
        "fluids": [ { "name": "water", "rest_density": 1000 } ],
        "blocks": [ { "min": [0.0, 0.0], "max": [0.12, 0.1], "fluid": "water" },
                    { "min": [0.28, 0.0], "max": [1.0, 0.1], "fluid": "water" } ]
      },
      "player": { "start": [0.2, 0.0], "capacity": 4, "absorb_rate": 6, "release_rate": 4, "dye_unit_mass": 0.5 }
    })";
    auto parsed = parse_scene(json, "pbf_sponge.json");
    INFO(parsed.error());
    REQUIRE(parsed);
    const ParticleConfig& pc = *parsed->particles;
    auto sim = start(*parsed, false, 32);
    const Player& player = *sim->player();
    for (int f = 0; f < 3; ++f) {
        sim->set_player_input({});
        if (!sim->advance(false)) FAIL("frame " << f << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
    }
    sim->finish();
    const double m0 = total_mass(particles(*sim));
    double absorbed = 0, released = 0, worst = 0, worst_comp = 0;
    for (int frame = 3; frame < 300; ++frame) {
        const int phase = frame % 100;
        PlayerInputs in;
        in.move = phase < 90 ? 0.4 * std::sin(frame * 0.05) : 0.0;
        in.absorb = phase < 40;
        in.release = phase >= 50 && phase < 80;
        sim->set_player_input(in);
        if (!sim->advance(false)) FAIL("frame " << frame << ": " << (sim->blowup() ? sim->blowup()->message() : "?"));
        for (const PlayerRecord& r : sim->take_player_records()) {
            absorbed += r.absorbed_particles;
            released += r.released_particles;
        }
        if (phase != 99 && phase != 49) continue;
        sim->finish();
        const std::vector<P> ps = particles(*sim);
        const double held = player.held({FluidSystem::Particles, 0});
        const double err = std::abs(total_mass(ps) + held - m0) / m0;
        worst = std::max(worst, err);
        worst_comp = std::max(worst_comp, density_error(ps, pc).compression);
    }
    INFO("absorbed " << absorbed << " kg, released " << released << " kg; worst mass error " << worst
                     << ", worst mean compression " << worst_comp);
    CHECK(absorbed > 2.0);
    CHECK(worst <= 1e-5);
    CHECK(worst_comp <= 0.06);
    CHECK_FALSE(sim->blowup());
    test::check_validation(*sim);
}
