// The GPU particle fluid (SPH, docs/kernels.md "Particle fluid") against physics, through the
// public Simulation: a settled column (density, hydrostatic pressure), conservation and
// boundaries, buoyancy of two fluids, surface tension rounding a square, stability and blow-up
// detection, emitters and kill zones. Determinism and the passes a particle scene records are
// in gpu/test_sph_engine.cpp.
//
// Lavapipe runs Vulkan on the CPU (~60 us per dispatch, ~1 us per particle per pass), so every
// system is small: 36 to 600 particles, each chosen so that the property still has a scale to
// show itself (stated in each test). Every assertion states its tolerance and why next to it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "slosh/simulation.hpp"
#include "sph/emission.hpp"
#include "sph/time_step.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

namespace {

constexpr double kG = 9.81;

glm::dvec2 centroid(const std::vector<P>& ps, int f) {
    glm::dvec2 c{0.0};
    double m = 0;
    for (const P& p : ps)
        if (p.fluid == f) {
            c += p.m * p.x;
            m += p.m;
        }
    return c / m;
}

// --- 1. the settled column -----------------------------------------------------------------

// A 0.4 m x 0.6 m column of water (20 x 30 = 600 particles, spacing h/2) filling the width of
// its tank, settled for 1.5 s from the lattice at rest. 600 particles give 30 rows: the bulk
// (farther than h = 2 rows from the surface and the walls) has ~390 particles and 13 rows of
// depth, enough to average the lattice noise and to see a pressure gradient.
// k = 1000: c = 31.6 m/s, compression g H / k = 0.6% (well under the 3% asked for density).
// mu = 20 kg/s (nu = 0.02 m^2/s): damps the acoustic ringing within the run; the viscous
// time-step limit 0.125 h^2 rho0 / mu = 10 ms stays far above the CFL limit 0.5 ms.
struct SettledColumn {
    double H0 = 0.6, width = 0.4, h = 0.04, s = 0.02, rho0 = 1000.0;
    double surface = 0, bulk_density = 0, band_y = 0, band_pressure = 0, ke_peak = 0, ke_end = 0, pe_scale = 0;
    int bulk_count = 0, band_count = 0;
    std::size_t validation = 0;
    std::vector<std::string> messages;
};

const SettledColumn& settled_column() {
    static const SettledColumn c = [] {
        SettledColumn r;
        ParticleConfig pc;
        pc.domain = {0.4f, 0.8f};
        pc.h = 0.04f;
        pc.capacity = 1024;
        pc.eos = EquationOfState::Clamped;
        pc.fluids = {fluid("water", 1000, 1000, 20.0f)};
        pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.6f}, 0, {0, 0}}};
        auto sim = start(scene_of(pc));
        std::vector<P> ps;
        for (int f = 0; f < 90; ++f) {
            sim->advance(false);
            if (f % 5 == 4) {
                ps = particles(*sim);
                r.ke_peak = std::max(r.ke_peak, kinetic(ps));
            }
        }
        r.ke_end = kinetic(ps);
        r.pe_scale = total_mass(ps) * kG * r.H0;
        // The settled surface: the mean height of the top row (particles within s/2 of the
        // highest) plus s/2, the half spacing a lattice row stands for (as blocks are filled).
        double ymax = 0, top = 0;
        int ntop = 0;
        for (const P& p : ps) ymax = std::max(ymax, p.x.y);
        for (const P& p : ps)
            if (p.x.y > ymax - 0.5 * r.s) {
                top += p.x.y;
                ++ntop;
            }
        r.surface = top / ntop + 0.5 * r.s;
        const auto interior_x = [&](const P& p) { return p.x.x > r.h && p.x.x < r.width - r.h; };
        double rho = 0, pressure = 0, y = 0;
        for (const P& p : ps) {
            // Bulk: farther than h from the free surface, the floor and the side walls (the
            // kernel is truncated within h of them).
            if (interior_x(p) && p.x.y > r.h && p.x.y < r.surface - r.h) {
                rho += p.rho;
                ++r.bulk_count;
            }
            // The bottom band: one kernel radius above the floor (just outside its truncation).
            if (interior_x(p) && p.x.y >= r.h && p.x.y < 2 * r.h) {
                pressure += p.p;
                y += p.x.y;
                ++r.band_count;
            }
        }
        r.bulk_density = rho / r.bulk_count;
        r.band_pressure = pressure / r.band_count;
        r.band_y = y / r.band_count;
        r.validation = sim->validation_messages();
        r.messages = sim->validation_message_texts();
        return r;
    }();
    return c;
}

}  // namespace

TEST_CASE("a water column settles at rest density", "[sph][physics]") {
    const SettledColumn& c = settled_column();
    INFO("surface " << c.surface << " m, bulk density " << c.bulk_density << " over " << c.bulk_count
                    << " particles, kinetic energy peak " << c.ke_peak << " J, end " << c.ke_end << " J");
    REQUIRE(c.bulk_count > 200);   // the bulk is not empty (the surface was found)
    // Settled: the ringing of the first frames has decayed to under 1% of its peak energy
    // (measured 0.03%: 0.005 J of a 17 J peak), and is negligible against the column's potential energy scale.
    CHECK(c.ke_end < 0.01 * c.ke_peak);
    CHECK(c.ke_end < 1e-5 * c.pe_scale);
    // Mean bulk density within 3% of rho0: the clamped law lets the bulk compress by
    // p / k, at most g H / k = 0.6% at the floor (twice that with the pressure of the next
    // test); the lattice start is exactly rho0 (measured +0.6%).
    CHECK(std::abs(c.bulk_density / c.rho0 - 1.0) < 0.03);
    CHECK(c.bulk_density > c.rho0);   // and the weight does compress it (not an empty check)
    for (const std::string& m : c.messages) UNSCOPED_INFO(m);
    CHECK(c.validation == 0);
}

// Müller's symmetrised force f_i = -sum_j m_j (p_i + p_j) / (2 rho_j) grad W tends, in the
// continuum limit, to -(p_i/2) sum_j V_j grad W - (1/2) sum_j V_j p_j grad W = 0 - grad p / 2:
// the pressure the fluid feels is p/2 (docs/kernels.md "forces"), so at rest p/2 balances the
// weight above: p/2 = rho0 g depth. (Measured p / (rho0 g depth) = 2.1 to 2.4 at every depth.)
TEST_CASE("a settled column's bottom pressure is hydrostatic", "[sph][physics]") {
    const SettledColumn& c = settled_column();
    const double depth = c.surface - c.band_y, hydrostatic = 2.0 * c.rho0 * kG * depth;
    INFO("band at y = " << c.band_y << " m (" << c.band_count << " particles), depth " << depth << " m: pressure "
                        << c.band_pressure << ", rho0 g depth " << hydrostatic << ", ratio " << c.band_pressure / hydrostatic);
    REQUIRE(c.band_count > 20);
    // 10%: the surface height is known to ~s/2 = 0.01 m of a 0.5 m depth (2%), the band's
    // compression adds 1%; the rest is the SPH gradient's lattice error.
    CHECK(std::abs(c.band_pressure / hydrostatic - 1.0) < 0.10);
}

// --- 2. conservation and boundaries ---------------------------------------------------------

TEST_CASE("a dam break conserves mass and stays out of walls and obstacles", "[sph][physics]") {
    // A 0.24 m x 0.4 m dam (12 x 20 = 240 particles) collapsing through a box standing on the
    // floor and past a circle: the front reaches both within the run, so contacts with every
    // kind of surface (walls, box faces and corners, circle) are exercised many times.
    ParticleConfig pc;
    pc.domain = {0.8f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.fluids = {fluid("water", 1000, 1000, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.24f, 0.4f}, 0, {0, 0}}};
    Obstacle box;
    box.min = {0.42f, 0.0f};
    box.max = {0.5f, 0.12f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.65f, 0.1f};
    circle.radius = 0.05f;
    pc.obstacles = {box, circle};
    auto sim = start(scene_of(pc));
    const std::vector<P> initial = particles(*sim);
    const double mass0 = total_mass(initial);
    REQUIRE(initial.size() == 240);
    double closest = 1e9, front = 0;
    int outside = 0, inside_solid = 0, not_finite = 0, mass_changes = 0, count_changes = 0;
    for (int f = 0; f < 60; ++f) {
        sim->advance(false);
        const std::vector<P> ps = particles(*sim);
        count_changes += ps.size() != initial.size();
        mass_changes += total_mass(ps) != mass0;
        for (const P& p : ps) {
            not_finite += !finite(p);
            outside += p.x.x < 0 || p.x.y < 0 || p.x.x > pc.domain.x || p.x.y > pc.domain.y;
            for (const Obstacle& o : pc.obstacles) {
                const double d = distance(o, p.x);
                closest = std::min(closest, d);
                inside_solid += d < 0.0;
            }
            front = std::max(front, p.x.x);
        }
    }
    INFO("closest approach to an obstacle " << closest << " m (skin " << 0.1 * pc.h << "), front " << front << " m");
    CHECK(front > double(circle.center.x));   // the flow did pass both obstacles
    // Exact: no kill zone, so no mass is created or removed (bitwise equal sums, same count).
    CHECK(mass_changes == 0);
    CHECK(count_changes == 0);
    CHECK(not_finite == 0);
    // Exact: walls are applied last and clamp into [b, L - b].
    CHECK(outside == 0);
    // Exact: a particle that ends a substep within the skin b = 0.1 h is put back onto it.
    CHECK(inside_solid == 0);
    check_validation(*sim);
}

// --- 3. buoyancy of two immiscible fluids ----------------------------------------------------

TEST_CASE("a heavy fluid on top of a light one sinks below it", "[sph][physics]") {
    // 0.4 m wide tank; light fluid (rho0 500) below, heavy (rho0 1000) above, 0.16 m each
    // (8 rows, 20 columns each: 320 particles; ~4 kernel radii per layer, enough for each
    // layer to have a bulk and for the interface to roll over). A flat interface on a lattice would sit in
    // unstable equilibrium until rounding noise grows, so the interface has a 2-row step at
    // mid-width: a finite Rayleigh-Taylor seed at the tank's longest mode.
    // Stability: the reference found that two rest densities can gain energy (a light
    // particle next to heavy ones sums a density above its rho0, and with negative
    // pressures the block's surface stores elastic energy). Here: the clamped law (no
    // tension), viscosity 2 kg/s (0.5 kg/s doubles the spurious kick below), interface
    // tension 2 (it smooths the interface; side runs: crossing at 1.33 s with it, 1.5 s
    // without; a ratio of 0.7 instead of 0.5 had not crossed after 2 s). The test bounds the
    // speed to show it stays stable.
    ParticleConfig pc;
    pc.domain = {0.4f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.interface_tension = 2.0f;
    pc.fluids = {fluid("heavy", 1000, 400, 2.0f, 0.0f, 0.0f), fluid("light", 500, 400, 2.0f, 0.0f, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.14f}, 1, {0, 0}},
                 {{0.0f, 0.14f}, {0.2f, 0.18f}, 1, {0, 0}},
                 {{0.2f, 0.14f}, {0.4f, 0.18f}, 0, {0, 0}},
                 {{0.0f, 0.18f}, {0.4f, 0.32f}, 0, {0, 0}}};
    auto sim = start(scene_of(pc));
    std::vector<P> ps = particles(*sim);
    const glm::dvec2 heavy0 = centroid(ps, 0), light0 = centroid(ps, 1);
    REQUIRE(heavy0.y > light0.y + 0.1);   // the heavy fluid does start on top
    double crossed = -1, peak_speed = 0;
    int not_finite = 0;
    glm::dvec2 heavy = heavy0, light = light0;
    const int frames = 120;   // 2 s
    for (int f = 0; f < frames; ++f) {
        sim->advance(false);
        if (f % 5 != 4) continue;
        ps = particles(*sim);
        for (const P& p : ps) not_finite += !finite(p);
        peak_speed = std::max(peak_speed, max_speed(ps));
        heavy = centroid(ps, 0);
        light = centroid(ps, 1);
        if (crossed < 0 && heavy.y < light.y) crossed = (f + 1) / 60.0;
    }
    INFO("heavy centroid y " << heavy0.y << " -> " << heavy.y << ", light " << light0.y << " -> " << light.y
                             << ", crossed at t = " << crossed << " s, peak speed " << peak_speed << " m/s");
    CHECK(not_finite == 0);
    // Crossing time: the linear Rayleigh-Taylor rate sqrt(A g k) with A = 1/3 and the tank
    // mode k = 2 pi / 0.8 m is 5 /s; from a 0.04 m step to the 0.16 m layer depth takes ~0.3 s
    // of growth plus the fall and the viscous drag, so 2 s is the stated bound (measured 1.33 s).
    CHECK(crossed > 0);
    CHECK(crossed <= frames / 60.0);
    // At the end, separated: the heavy centroid below the light one by a fifth of the 0.16 m
    // full separation (measured 0.049 m at 2 s, still growing: 0.09 m at 3 s in a side run).
    CHECK(light.y - heavy.y > 0.03);
    // Stable: the fall from 0.16 m reaches sqrt(2 g 0.16) = 1.8 m/s; on top of that the
    // density-ratio artefact kicks the interface particles apart in the first frames
    // (measured peak 4.9 m/s; 7.7 with mu = 0.5). A blow-up goes far beyond: bound 6 m/s.
    CHECK(peak_speed < 6.0);
    check_validation(*sim);
}

// --- 4. surface tension ----------------------------------------------------------------------

namespace {

// Roundness of the outline: the largest distance from the centroid in each of 16 angular
// sectors, max over min of those. A square seen this way gives ~1.38 (corner vs edge
// centre, sampled in sectors), a circle 1.
double outline_ratio(const std::vector<P>& ps) {
    glm::dvec2 c{0.0};
    for (const P& p : ps) c += p.x;
    c /= double(ps.size());
    constexpr int kSectors = 16;
    std::vector<double> r(kSectors, 0.0);
    for (const P& p : ps) {
        const glm::dvec2 d = p.x - c;
        const double a = std::atan2(d.y, d.x) + std::numbers::pi;
        const int k = std::min(kSectors - 1, int(a / (2 * std::numbers::pi) * kSectors));
        r[std::size_t(k)] = std::max(r[std::size_t(k)], glm::length(d));
    }
    return *std::max_element(r.begin(), r.end()) / *std::min_element(r.begin(), r.end());
}

}  // namespace

TEST_CASE("surface tension rounds a square blob", "[sph][physics]") {
    // A 0.28 m square (14 x 14 = 196 particles) in a 1 m box without gravity: 0.36 m from every
    // wall, farther than h = 0.04 m, so only its own forces act. 14 particles a side resolve
    // the corner (the outline ratio starts at ~1.38) while costing little.
    ParticleConfig pc;
    pc.domain = {1.0f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 256;
    pc.gravity = {0.0f, 0.0f};
    // sigma = 1 with mu = 10 rounds monotonically (side runs: ratio 1.32 -> 1.10 at 0.7 s ->
    // 1.02 at 1.5 s); with mu = 2, or sigma 2-5, the drop overshoots, oscillates and sheds
    // particles, which this outline measure (a max per sector) reads as un-rounding.
    pc.fluids = {fluid("drop", 1000, 200, 10.0f, 1.0f)};
    pc.blocks = {{{0.36f, 0.36f}, {0.64f, 0.64f}, 0, {0, 0}}};
    auto sim = start(scene_of(pc));
    const double before = outline_ratio(particles(*sim));
    std::vector<double> trace;
    for (int f = 0; f < 90; ++f) {
        sim->advance(false);
        if (f % 15 == 14) trace.push_back(outline_ratio(particles(*sim)));
    }
    const std::vector<P> ps = particles(*sim);
    const double after = outline_ratio(ps);
    std::string t;
    for (double x : trace) t += " " + std::to_string(x);
    INFO("outline max/min radius: start " << before << ", every 1/4 s:" << t);
    CHECK(before > 1.3);   // it does start square
    // Rounded: the excess over a circle (ratio - 1) at least halved after 1.5 s (measured
    // 0.32 -> 0.02). The capillary time sqrt(rho R^3 / sigma) is ~2 s for R = 0.15 m.
    CHECK(after - 1.0 < 0.5 * (before - 1.0));
    int not_finite = 0;
    for (const P& p : ps) not_finite += !finite(p);
    CHECK(not_finite == 0);
    check_validation(*sim);
}

// --- 5. stability and blow-up ----------------------------------------------------------------

namespace {

// The dam of the conservation test without obstacles: k = 1000 (c = 31.6 m/s), mu = 1.
ParticleConfig dam(int substeps_divisor, int* substeps_out = nullptr) {
    ParticleConfig pc;
    pc.domain = {0.8f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.fluids = {fluid("water", 1000, 1000, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.24f, 0.4f}, 0, {0, 0}}};
    // The largest substep the adaptive rule allows for the initial state (at rest, |a| = g).
    const double dt = sph::adaptive_dt(pc, 0.0, kG);
    const int n = int(std::ceil((1.0 / 60.0) / dt));
    pc.substeps = n / substeps_divisor;
    if (substeps_out) *substeps_out = n;
    return pc;
}

}  // namespace

TEST_CASE("a dam break at the largest adaptive substep stays bounded for 2000 substeps", "[sph][stability]") {
    int n = 0;
    const ParticleConfig pc = dam(1, &n);
    auto sim = start(scene_of(pc));
    const int frames = (2000 + pc.substeps - 1) / pc.substeps;
    double peak = 0;
    int not_finite = 0, outside = 0;
    bool ok = true;
    for (int f = 0; f < frames && ok; ++f) {
        ok = sim->advance(false);
        if (f % 4 != 3 && f != frames - 1) continue;
        const std::vector<P> ps = particles(*sim);
        peak = std::max(peak, max_speed(ps));
        for (const P& p : ps) {
            not_finite += !finite(p);
            outside += p.x.x < 0 || p.x.y < 0 || p.x.x > pc.domain.x || p.x.y > pc.domain.y;
        }
    }
    INFO(pc.substeps << " substeps per frame, " << frames * pc.substeps << " substeps, peak speed " << peak << " m/s");
    CHECK(ok);
    CHECK_FALSE(sim->blowup());
    CHECK(not_finite == 0);
    CHECK(outside == 0);
    // A 0.4 m column falls at most sqrt(2 g 0.4) = 2.8 m/s; the front's jet and the run-up on
    // the far wall add some: bound twice that, 5.6 m/s (measured 3.8).
    CHECK(peak < 2.0 * std::sqrt(2.0 * kG * 0.4));
    check_validation(*sim);
}

// At 4x the adaptive substep this dam goes unstable without ever overflowing (measured
// before the detector existed: peak speed 70 m/s over 2000 substeps against 3.8 m/s at 1x;
// the walls clamp positions and the instability disperses the particles that drive it). The
// integrate pass flags a particle that moves more than h in one substep (docs/kernels.md
// "Time step"), which the 1x run never does (|v| dt < 0.4 h by the rule), so the blow-up is
// reported with the pass and step, and nothing more is delivered.
TEST_CASE("a dam break at 4x the adaptive substep is reported as a blow-up", "[sph][stability]") {
    int n = 0;
    const ParticleConfig pc = dam(4, &n);
    REQUIRE(double(n) / pc.substeps >= 4.0);
    auto sim = start(scene_of(pc));
    int frames = 0, delivered = 0;
    for (; frames < 2000 / pc.substeps + 1; ++frames) {
        if (!sim->advance(true)) break;
        while (sim->take_image(false)) ++delivered;
    }
    sim->finish();
    while (sim->take_image(false)) ++delivered;
    INFO("substeps " << n << " -> " << pc.substeps << ", stopped after " << frames << " frames");
    REQUIRE(sim->blowup());
    const Blowup& b = *sim->blowup();
    INFO(b.message());
    CHECK(b.kind == Blowup::Kind::Cfl);
    CHECK(b.pass == "integrate");
    CHECK(b.message().find("step " + std::to_string(b.step)) != std::string::npos);
    CHECK(frames < 2000 / pc.substeps + 1);   // detected within the 2000 substeps
    CHECK(delivered == b.frame);               // no frame from the blow-up on
    check_validation(*sim);
}

// The reporting contract on a second, very different scene: a viscous drop (mu = 1000 kg/s,
// viscosity limits the step) of 8 x 4 particles at spacing h / 8 (a drop of 1 x 0.5 h) in the
// corner of a 4h x 4h box,
// run at one substep per frame (~4000x its rule). It is caught as a CFL violation in
// 'integrate' at step 1. Checked: blowup() names a pass of the step and the step, advance()
// returns false and keeps doing so, no image is delivered from the blow-up frame on, nothing
// crashes.
TEST_CASE("a blow-up in the particle fluid stops the simulation and names the pass and step", "[sph][stability]") {
    ParticleConfig pc;
    pc.domain = {0.16f, 0.16f};   // the smallest box the scene rules allow at this h: 4 h
    pc.h = 0.04f;
    pc.spacing = 0.005f;
    pc.capacity = 64;
    pc.fluids = {fluid("honey", 1000, 200, 1000.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.04f, 0.02f}, 0, {0, 0}}};
    const double dt = sph::adaptive_dt(pc, 0.0, kG);
    const int n = int(std::ceil((1.0 / 60.0) / dt));
    pc.substeps = 1;   // one substep per frame: ~4000x the rule
    auto sim = start(scene_of(pc));
    int delivered = 0, frames = 0, refused_advances = 0;
    for (; frames < 60; ++frames) {
        if (!sim->advance(true)) break;
        while (sim->take_image(false)) ++delivered;
    }
    sim->finish();
    while (sim->take_image(false)) ++delivered;
    for (int k = 0; k < 3; ++k) refused_advances += !sim->advance(true);
    INFO("substeps " << n << " -> " << pc.substeps);
    REQUIRE(sim->blowup());
    const Blowup& b = *sim->blowup();
    INFO(b.message());
    const std::vector<std::string> step = sim->step_passes();
    CHECK(std::find(step.begin(), step.end(), b.pass) != step.end());
    CHECK(b.pass != "import");   // no emission in this scene: a substep pass wrote it
    CHECK(b.step == b.frame);    // one step per frame: the global step is the frame
    CHECK(b.values > 0);
    CHECK(b.message().find("'" + b.pass + "'") != std::string::npos);
    CHECK(b.message().find("step " + std::to_string(b.step)) != std::string::npos);
    CHECK(frames < 60);                 // advance() returned false
    CHECK(refused_advances == 3);       // and keeps returning false
    CHECK(delivered == b.frame);        // every frame before the blow-up, none from it on
    CHECK_FALSE(sim->take_image(true)); // nothing more arrives
    check_validation(*sim);
}

// The viscous rule uses the smallest density a particle can have, its own mass's m W(0)
// (docs/kernels.md "Time step"): a drop smaller than h sums only ~0.2-0.5 rho0, and with
// rho0 in the rule (as before) the drop in a cup of side h reached 25-130 m/s from rest at the "allowed" step.
TEST_CASE("a viscous drop smaller than h stays bounded at the adaptive substep", "[sph][stability]") {
    ParticleConfig pc;
    pc.domain = {0.16f, 0.16f};   // the smallest box the scene rules allow at this h: 4 h
    pc.h = 0.04f;
    pc.spacing = 0.005f;
    pc.capacity = 64;
    pc.fluids = {fluid("honey", 1000, 200, 1000.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.04f, 0.02f}, 0, {0, 0}}};
    const double dt = sph::adaptive_dt(pc, 0.0, kG);
    // Ten substeps of the rule's size per frame (a frame of 1/60 s would need ~4200, over
    // the scene limit of kMaxSubsteps).
    pc.substeps = 10;
    auto sim = start(scene_of(pc, float(10.0 * dt * (1.0 - 1e-6))));
    double peak = 0;
    for (int f = 0; f < 2000 / pc.substeps + 1 && sim->advance(false); ++f) peak = std::max(peak, max_speed(particles(*sim)));
    INFO(pc.substeps << " substeps per frame, peak speed " << peak << " m/s");
    CHECK_FALSE(sim->blowup());
    // Falling 0.02 m gives 0.6 m/s; viscosity only slows it. Bound 1 m/s.
    CHECK(peak < 1.0);
    check_validation(*sim);
}

// --- 6. emitters, kill zones, capacity -------------------------------------------------------

TEST_CASE("a hose emits at its rate", "[sph][physics]") {
    // 300 particles/s through a 0.06 m nozzle (3 across at spacing 0.02) for 0.5 s: 150
    // particles, 50 rows. Counts only, so the small number is as good as a large one.
    ParticleConfig pc;
    pc.domain = {1.0f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.fluids = {fluid("water", 1000, 200, 1.0f)};
    Hose hose;
    hose.position = {0.1f, 0.8f};
    hose.direction = {1.0f, 0.0f};
    hose.speed = 1.0f;
    hose.rate = 300.0f;
    hose.width = 0.06f;
    pc.hoses = {hose};
    auto sim = start(scene_of(pc));
    for (int f = 0; f < 30; ++f) sim->advance(false);
    sim->finish();
    const double T = sim->time(), expected = double(hose.rate) * T;
    const int across = int(std::lround(double(hose.width) / double(pc.lattice())));
    const std::size_t live = sim->particle_snapshot().count;
    INFO("t = " << T << " s, expected " << expected << ", alive " << sim->particle_stats()->alive << ", live " << live);
    CHECK(std::abs(double(live) - expected) <= across);   // within one row of the nozzle
    CHECK(sim->particle_stats()->alive == live);
    CHECK(sim->particle_stats()->refused == 0);
    check_validation(*sim);
}

TEST_CASE("a burst adds exactly its count at its time", "[sph][physics]") {
    ParticleConfig pc;
    pc.domain = {1.0f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.fluids = {fluid("water", 1000, 200, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.2f, 0.1f}, 0, {0, 0}}};   // 10 x 5 = 50
    Burst burst;
    burst.time = 0.25f;   // the first step with t >= 0.25 s: frame 15 at dt = 1/60 (t = 0.25000001)
    burst.position = {0.6f, 0.6f};
    burst.radius = 0.05f;
    burst.count = 37;
    burst.speed = 0.5f;
    pc.bursts = {burst};
    auto sim = start(scene_of(pc));
    std::vector<std::size_t> live;
    for (int f = 0; f < 20; ++f) {
        sim->advance(false);
        live.push_back(sim->particle_snapshot().count);
    }
    INFO("live after frames 13..16: " << live[13] << " " << live[14] << " " << live[15] << " " << live[16]);
    CHECK(live[14] == 50);        // before its time: the block only
    CHECK(live[15] == 50 + 37);   // exactly `count` more, in the frame whose step reaches 0.25 s
    CHECK(live[19] == 50 + 37);   // once
    check_validation(*sim);
}

TEST_CASE("a kill zone removes the particles that enter it and exactly their mass", "[sph][physics]") {
    // Two fluids of different particle mass (rho0 1000 and 600) fall onto a floor whose left
    // third is a kill zone: a known mass per particle of each fluid lets the removed mass be
    // checked exactly against the removed counts. 2 x 80 particles.
    ParticleConfig pc;
    pc.domain = {0.6f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 256;
    pc.fluids = {fluid("water", 1000, 400, 1.0f), fluid("light", 600, 400, 1.0f)};
    pc.blocks = {{{0.1f, 0.2f}, {0.26f, 0.4f}, 0, {0, 0}}, {{0.26f, 0.2f}, {0.42f, 0.4f}, 1, {0, 0}}};
    pc.kill_zones = {{{0.0f, 0.0f}, {0.2f, 0.06f}}};
    auto sim = start(scene_of(pc));
    const std::vector<P> before = particles(*sim);
    std::map<int, int> n0, n1;
    std::map<int, double> mass_of;
    for (const P& p : before) {
        ++n0[p.fluid];
        mass_of[p.fluid] = p.m;
    }
    for (int f = 0; f < 45; ++f) sim->advance(false);
    const std::vector<P> after = particles(*sim);
    for (const P& p : after) ++n1[p.fluid];
    const int killed0 = n0[0] - n1[0], killed1 = n0[1] - n1[1];
    const double removed = total_mass(before) - total_mass(after);
    INFO("killed " << killed0 << " water, " << killed1 << " light; alive (stats) " << sim->particle_stats()->alive
                   << ", live " << after.size());
    CHECK(killed0 + killed1 > 0);                         // it did remove particles
    CHECK(after.size() > 0);                              // not all of them
    CHECK(removed == killed0 * mass_of[0] + killed1 * mass_of[1]);   // exact: sums of equal floats
    for (const P& p : after) {
        const bool in_zone = p.x.x >= 0.0 && p.x.x <= 0.2 && p.x.y >= 0.0 && p.x.y <= 0.06;
        CHECK_FALSE(in_zone);   // nobody alive inside the zone
    }
    check_validation(*sim);
}

// Kills are counted when their frame retires (harvest), although their slots are reused only
// two frames later; so after finish() the run summary's alive count is exact.
TEST_CASE("particle_stats().alive counts only live particles after kills", "[sph][physics]") {
    ParticleConfig pc;
    pc.domain = {0.6f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 256;
    pc.fluids = {fluid("water", 1000, 400, 1.0f)};
    pc.blocks = {{{0.0f, 0.1f}, {0.2f, 0.3f}, 0, {0, 0}}};
    pc.kill_zones = {{{0.0f, 0.0f}, {0.6f, 0.06f}}};   // the whole floor
    auto sim = start(scene_of(pc));
    // Measured, every other frame (alive / live): frame 7: 100 / 80, 9: 80 / 50, 11: 50 / 20.
    for (int f = 0; f < 10; ++f) sim->advance(false);
    const std::size_t live = sim->particle_snapshot().count;
    INFO("alive (stats) " << sim->particle_stats()->alive << ", live " << live);
    CHECK(live < 100);   // the killing is under way
    CHECK(live > 0);     // and not over
    CHECK(sim->particle_stats()->alive == live);
    check_validation(*sim);
}

TEST_CASE("emission past capacity is refused and counted and never overruns", "[sph][physics]") {
    // Capacity 100: a 64-particle block plus a hose of 600/s for 0.5 s (300 particles) would
    // need 364 slots. The expected emission is counted by running the engine's own host-side
    // emitter (sph::Emitters) over the same steps.
    ParticleConfig pc;
    pc.domain = {1.0f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 100;
    pc.fluids = {fluid("water", 1000, 200, 1.0f)};
    pc.blocks = {{{0.0f, 0.0f}, {0.16f, 0.16f}, 0, {0, 0}}};   // 8 x 8 = 64
    Hose hose;
    hose.position = {0.5f, 0.8f};
    hose.direction = {0.0f, -1.0f};
    hose.rate = 600.0f;
    hose.width = 0.06f;
    pc.hoses = {hose};
    const SceneConfig scene = scene_of(pc);
    auto sim = start(scene);
    sph::Emitters host(pc);
    std::uint64_t emitted = 64;
    std::uint32_t worst_alive = 0;
    for (int f = 0; f < 30; ++f) {
        emitted += host.emit(double(f) * double(scene.time.dt), double(scene.time.dt)).size();
        sim->advance(false);
        worst_alive = std::max(worst_alive, sim->particle_stats()->alive);
    }
    sim->finish();
    const ParticleStats st = *sim->particle_stats();
    const std::size_t live = sim->particle_snapshot().count;
    INFO("emitted " << emitted << ", alive " << st.alive << ", live " << live << ", refused " << st.refused);
    CHECK(emitted > 300);                            // far past capacity
    CHECK(worst_alive <= std::uint32_t(pc.capacity));
    CHECK(live == std::size_t(pc.capacity));          // full, not overrun
    CHECK(st.refused == emitted - std::uint64_t(pc.capacity));   // every emission accounted for
    check_validation(*sim);
}

// --- 7. the energy and speed monitor, and the emitters' lattice rate -----------------------

namespace {

// A hose of 4 particles across (width 0.08 m at spacing 0.02) at 2 m/s into a 1 x 1 m tank:
// its lattice rate is speed x across / spacing = 400 particles/s.
ParticleConfig hose_tank(float rate_share) {
    ParticleConfig pc;
    pc.domain = {1.0f, 1.0f};
    pc.h = 0.04f;
    pc.capacity = 1024;
    pc.fluids = {fluid("water", 1000, 1000, 8.0f)};   // above the floor 0.005 rho0 h sqrt(k) = 6.3
    Hose hose;
    hose.position = {0.1f, 0.7f};
    hose.direction = {1.0f, 0.0f};
    hose.speed = 2.0f;
    hose.width = 0.08f;
    hose.rate = 400.0f * rate_share;
    pc.hoses = {hose};
    pc.energy_margin = 1.05f;   // the monitor is off by default in Müller's mode; on here
    pc.speed_margin = 3.0f;
    return pc;
}

}  // namespace

// The "spray" blow-up: a hose faster than its lattice holds stacks rows closer than the
// spacing; Müller's pressure turns the overlap into kinetic energy nothing supplied. The
// monitor (docs/stability.md) compares E_kin + E_pot with what the scene started with plus
// what the hose brought (1/2 m v^2 + m g y of each new particle) and reports the first step
// above 1.05x that budget, or above 3x the speed bound, as a blow-up naming the pass and the
// step. Measured (Müller's mode, viscosity above its floor): at 1.12x (the case) the
// peak speed reaches 7.6 m/s from a 2 m/s hose within 3 frames and the energy 1.3x its budget
// at step 2; at 1x the peak stays at 2-4.7 m/s (the fall from 0.7 m gives 4.2) and nothing is
// reported in 90 frames.
TEST_CASE("the energy monitor reports a hose blown into spray and passes one within its lattice rate",
          "[sph][stability]") {
    SECTION("1.12x the lattice rate: reported") {
        const ParticleConfig pc = hose_tank(1.12f);
        const std::vector<std::string> warnings = scene_warnings(scene_of(pc));
        REQUIRE(warnings.size() == 1);
        CHECK(warnings[0].find("particles.hoses[0].rate: 448") != std::string::npos);
        CHECK(warnings[0].find("400") != std::string::npos);   // the rate that fits
        auto sim = start(scene_of(pc));
        int frames = 0;
        for (; frames < 90; ++frames)
            if (!sim->advance(false)) break;
        sim->finish();
        REQUIRE(sim->blowup());
        const Blowup& b = *sim->blowup();
        INFO(b.message());
        CHECK((b.kind == Blowup::Kind::Energy || b.kind == Blowup::Kind::Speed || b.kind == Blowup::Kind::Cfl));
        CHECK(b.message().find("step " + std::to_string(b.step)) != std::string::npos);
        if (b.kind != Blowup::Kind::Cfl) {
            CHECK(b.pass == "check_energy");
            CHECK(b.value > b.bound);
        }
        CHECK(frames < 90);
        check_validation(*sim);
    }
    SECTION("1x the lattice rate: not reported") {
        const ParticleConfig pc = hose_tank(1.0f);
        CHECK(scene_warnings(scene_of(pc)).empty());
        auto sim = start(scene_of(pc));
        for (int f = 0; f < 90; ++f) REQUIRE(sim->advance(false));
        sim->finish();
        INFO((sim->blowup() ? sim->blowup()->message() : std::string("no blow-up")));
        CHECK_FALSE(sim->blowup());
        CHECK(sim->particle_stats()->alive > 500);   // 400/s x 1.5 s = 600 emitted
        check_validation(*sim);
    }
}
