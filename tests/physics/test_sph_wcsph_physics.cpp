// The weakly compressible solver (particles.solver "wcsph") against physics through the public
// Simulation: a pool at rest stays at rest and at its rest density with no physical viscosity,
// and a dam break runs against the published front (docs/accuracy.md). Small systems: lavapipe
// runs ~60 us per dispatch and wcsph takes ~40-90 substeps per frame (c0 = 10 v_max).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

#include "slosh/simulation.hpp"
#include "support/simulation.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::test;

namespace {

ParticleConfig wcsph_pool() {
    ParticleConfig pc;
    pc.solver = ParticleSolver::Wcsph;
    pc.domain = {0.4f, 0.4f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.friction = 0.0f;   // free slip
    FluidType water;
    water.name = "water";
    water.viscosity = 0.0f;   // inviscid: only Monaghan's artificial viscosity (alpha 0.05)
    pc.fluids = {water};
    pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.24f}, 0, {0, 0}}};   // 20 x 12 = 240 particles, 0.24 m deep
    return pc;
}

}  // namespace

// Tait with c0 = 10 sqrt(2 g D) (= 21.7 m/s) compresses the 0.24 m column by rho g D / (rho0 c0^2)
// ~ 0.5 % at the floor (Monaghan 1994: c0 >= 10 v_max keeps it near 1 %). Stated bounds, after
// 2 s: mean |rho/rho0 - 1| over particles deeper than h below the surface <= 1 %, max <= 3 %;
// the pool stays calm inviscid: peak speed < 0.15 m/s (the prototype measured 0.05-0.06 m/s
// after 3 s; the start from an unsettled lattice rings first); no monitor report.
TEST_CASE("a wcsph pool at rest stays calm and within 1 % of its rest density, inviscid", "[sph][physics][wcsph]") {
    const ParticleConfig pc = wcsph_pool();
    auto sim = start(scene_of(pc));
    const int frames = 120;
    int substeps = 0;
    for (int f = 0; f < frames; ++f) {
        REQUIRE(sim->advance(false));
        substeps = std::max(substeps, sim->particle_stats()->substeps);
    }
    sim->finish();
    const std::vector<P> ps = particles(*sim);
    REQUIRE(ps.size() == 240);
    double top = 0;
    for (const P& p : ps) top = std::max(top, p.x.y);
    double sum = 0, worst = 0, peak = 0;
    int interior = 0;
    for (const P& p : ps) {
        peak = std::max(peak, glm::length(p.v));
        if (p.x.y > top - double(pc.h)) continue;
        const double e = std::abs(p.rho / 1000.0 - 1.0);
        sum += e;
        worst = std::max(worst, e);
        ++interior;
    }
    const double mean = sum / interior;
    INFO(interior << " interior particles: mean |rho/rho0 - 1| " << mean << ", max " << worst << ", peak speed " << peak
                  << " m/s, surface " << top << " m, " << substeps << " substeps per frame");
    REQUIRE(interior > 150);
    CHECK(mean <= 0.01);
    CHECK(worst <= 0.03);
    CHECK(peak < 0.15);
    CHECK(top > 0.22);   // no collapse: the surface within 2 cm of its 0.24 m (rows sit at s/2 below it)
    CHECK_FALSE(sim->blowup());
    check_validation(*sim);
}

// Coulomb wall friction (docs/kernels.md): the tangential velocity loses at most mu_f x the
// normal velocity change the wall's pressure gave in that substep, so the friction a flow
// feels is set by its momentum exchange with the wall, not by how many substeps it is cut
// into. The h = 0.04 dam (800 particles), front Z = max x / a at T = 2.1 (18 frames), mu_f 0.2,
// at 90 and 180 substeps per frame. Measured: Z 2.582 / 2.597 (0.6 % apart), against 2.656 /
// 2.660 frictionless (friction slows the front by 2.8 %). Bounds: the two substep counts within
// 1.5 %; friction slows the front by 1-6 %. (Müller's rule, a fraction of v_t per contact per
// substep, moved Z by 2.4 % between 40 and 80 substeps, measured in the same session.)
TEST_CASE("wcsph's Coulomb wall friction slows a dam break the same at twice the substeps", "[sph][physics][wcsph][slow]") {
    auto front = [](float mu_f, int substeps) {
        ParticleConfig pc;
        pc.solver = ParticleSolver::Wcsph;
        pc.domain = {1.6f, 1.0f};
        pc.h = 0.04f;
        pc.capacity = 1024;
        pc.substeps = substeps;
        pc.friction = mu_f;
        FluidType w;
        w.name = "water";
        w.viscosity = 0.0f;
        pc.fluids = {w};
        pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.8f}, 0, {0, 0}}};
        auto sim = start(scene_of(pc));
        for (int f = 0; f < 18; ++f) REQUIRE(sim->advance(false));
        sim->finish();
        double x = 0;
        for (const P& p : particles(*sim)) x = std::max(x, p.x.x);
        check_validation(*sim);
        return x / 0.4;
    };
    const double slip = front(0.0f, 90), coarse = front(0.2f, 90), fine = front(0.2f, 180);
    INFO("Z(T = 2.1): free slip " << slip << ", mu_f 0.2 at 90 substeps " << coarse << ", at 180 " << fine);
    CHECK(std::abs(fine - coarse) / coarse < 0.015);
    CHECK(coarse < 0.99 * slip);
    CHECK(coarse > 0.94 * slip);
}

// Determinism (docs/architecture.md): the same wcsph scene gives byte-identical particles. The
// neighbour lists follow the sorted cell order and every sum runs in list order.
TEST_CASE("a wcsph scene runs byte-identically twice", "[sph][wcsph]") {
    ParticleConfig pc = wcsph_pool();
    pc.blocks[0].velocity = {0.3f, 0.0f};   // a sloshing pool, not one at rest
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
