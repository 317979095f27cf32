// The weakly compressible solver (particles.solver "wcsph") against physics through the public
// Simulation: a pool at rest stays at rest and at its rest density with no physical viscosity,
// a dam break runs against the published front, and two fluids of different rest density
// meet without a spurious gap in the number-density sum (docs/accuracy.md). Small systems: lavapipe
// runs ~60 us per dispatch and wcsph takes ~40-90 substeps per frame (c0 = 10 v_max).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <limits>
#include <ostream>
#include <vector>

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

// Two fluids in a 0.4 m x 0.5 m tank, h = 0.04, spacing 0.02 m: 0.16 m of one (8 rows of 20)
// under 0.16 m of the other, rest densities 1000 (heavy) and 1000 / ratio (light), inviscid
// (Monaghan's alpha only), free slip. With `seed` the interface has a 2-row step at
// mid-width (the Rayleigh-Taylor seed of the Müller-mode buoyancy test in
// test_sph_physics.cpp), else it is flat. `watchdog` false turns the energy and speed
// monitor off, to measure what the mass density does instead of stopping at its blow-up.
struct Layers {
    double kick = 0;       // peak speed in the first 0.1 s, m/s
    double gap = 0;        // at 0.1 s: mean distance from each interface particle to the nearest particle of the other fluid, in spacings (1 at the start)
    double rho_err = 0;    // after the first frame: max |rho/rho0 - 1| over the interface particles
    double crossed = -1;   // when the heavy centroid first lies below the light one, s
    double separation = 0; // at the end: light minus heavy centroid height, m
    double peak = 0;       // peak speed over the run, m/s
    double final_speed = 0;  // peak speed at the end, m/s
    double drift = 0;      // at the end: the largest distance an interface particle moved from its start, in spacings
    int interface = 0;     // interface particles: the nearest particle of the other fluid within 1.01 spacings at the start
    bool blowup = false;
};

struct LayerCase {
    DensitySum sum = DensitySum::NumberDensity;
    double ratio = 2;
    bool heavy_on_top = true;
    bool seed = false;
    bool watchdog = true;
    int frames = 6;
};

Layers layers(const LayerCase& c) {
    ParticleConfig pc;
    pc.solver = ParticleSolver::Wcsph;
    pc.density_sum = c.sum;
    pc.domain = {0.4f, 0.5f};
    pc.h = 0.04f;
    pc.capacity = 512;
    pc.friction = 0.0f;
    if (!c.watchdog) {
        pc.energy_margin = 0.0f;
        pc.speed_margin = 0.0f;
    }
    FluidType heavy, light;
    heavy.name = "heavy";
    heavy.viscosity = 0.0f;
    light.name = "light";
    light.rest_density = float(1000.0 / c.ratio);
    light.viscosity = 0.0f;
    pc.fluids = {heavy, light};
    const int top = c.heavy_on_top ? 0 : 1, bottom = 1 - top;
    if (c.seed)
        pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.14f}, bottom, {0, 0}},
                     {{0.0f, 0.14f}, {0.2f, 0.18f}, bottom, {0, 0}},
                     {{0.2f, 0.14f}, {0.4f, 0.18f}, top, {0, 0}},
                     {{0.0f, 0.18f}, {0.4f, 0.32f}, top, {0, 0}}};
    else
        pc.blocks = {{{0.0f, 0.0f}, {0.4f, 0.16f}, bottom, {0, 0}}, {{0.0f, 0.16f}, {0.4f, 0.32f}, top, {0, 0}}};
    auto sim = start(scene_of(pc));
    const double s = pc.lattice();
    auto nearest_other = [](const std::vector<P>& ps, std::size_t i) {
        double best = std::numeric_limits<double>::infinity();
        for (const P& q : ps)
            if (q.fluid != ps[i].fluid) best = std::min(best, glm::length(q.x - ps[i].x));
        return best;
    };
    auto centroid_y = [](const std::vector<P>& v, int f) {
        double m = 0, y = 0;
        for (const P& p : v)
            if (p.fluid == f) {
                m += p.m;
                y += p.m * p.x.y;
            }
        return y / m;
    };
    std::vector<P> ps = particles(*sim);
    REQUIRE(ps.size() == 320);
    const std::vector<P> start_ps = ps;
    // The interface particles by slot (no kill zones and no reorder: slots keep their particles).
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (nearest_other(ps, i) < 1.01 * s) at.push_back(i);
    Layers out;
    out.interface = int(at.size());
    for (int f = 0; f < c.frames; ++f) {
        if (!sim->advance(false)) {
            out.blowup = true;
            break;
        }
        if (f >= 6 && f % 5 != 4 && f != c.frames - 1) continue;
        ps = particles(*sim);
        REQUIRE(ps.size() == 320);
        const double v = max_speed(ps);
        out.peak = std::max(out.peak, v);
        if (f < 6) out.kick = std::max(out.kick, v);
        if (f == 0)
            for (std::size_t i : at) {
                const double r0 = double(pc.fluids[std::size_t(ps[i].fluid)].rest_density);
                out.rho_err = std::max(out.rho_err, std::abs(ps[i].rho / r0 - 1.0));
            }
        if (f == 5) {
            double g = 0;
            for (std::size_t i : at) g += nearest_other(ps, i);
            out.gap = g / double(at.size()) / s;
        }
        const double hy = centroid_y(ps, 0), ly = centroid_y(ps, 1);
        if (out.crossed < 0 && hy < ly) out.crossed = (f + 1) / 60.0;
        out.separation = ly - hy;
        out.final_speed = v;
        out.drift = 0;
        for (std::size_t i : at) out.drift = std::max(out.drift, glm::length(ps[i].x - start_ps[i].x) / s);
    }
    sim->finish();
    if (!out.blowup) check_validation(*sim);
    return out;
}

std::ostream& operator<<(std::ostream& o, const Layers& l) {
    return o << "first 0.1 s peak " << l.kick << " m/s, gap " << l.gap << " spacings, interface |rho/rho0 - 1| " << l.rho_err
             << ", crossed at " << l.crossed << " s, separation " << l.separation << " m, peak " << l.peak
             << " m/s, final speed " << l.final_speed << " m/s, interface drift " << l.drift << " spacings"
             << (l.blowup ? ", BLEW UP" : "");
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

// The reorder by cell moves wcsph's particles between slots through a scratch of exactly the
// columns wcsph allocates (with surface tension its normals too; engine/sph/particle_fluid.cpp
// SlotState): the same sloshing pool with surface tension, reordered every 3 substeps, runs
// byte-identically twice and is the flow of the pool that never reorders, particle by particle
// (matched by id): only the order of the neighbour sums differs, so positions agree to float
// rounding grown over 10 frames (measured 2026-12-16: 2.5e-4 h at worst, 232 of 240 particles
// in another slot; a column left behind moves particles by a good part of a spacing). Bound:
// every particle within 1e-3 h of its unreordered self, and some in a different slot.
TEST_CASE("wcsph with the reorder by cell is the flow without it, and deterministic", "[sph][wcsph]") {
    ParticleConfig pc = wcsph_pool();
    pc.blocks[0].velocity = {0.3f, 0.0f};
    pc.fluids[0].surface_tension = 0.07f;
    auto run = [&](int reorder_every) {
        ParticleConfig c = pc;
        c.reorder_every = reorder_every;
        auto sim = start(scene_of(c));
        for (int f = 0; f < 10; ++f) REQUIRE(sim->advance(false));
        sim->finish();
        check_validation(*sim);
        return sim->particle_snapshot();
    };
    const ParticleSnapshot a = run(3), b = run(3), plain = run(0);
    REQUIRE(a.count == 240);
    REQUIRE(plain.count == 240);
    REQUIRE(a.rows.size() == b.rows.size());
    CHECK(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(a.rows[0])) == 0);
    std::map<std::uint32_t, std::size_t> row_of;
    for (std::size_t r = 0; r < plain.count; ++r) row_of[plain.ids[r]] = r;
    double worst = 0;
    int moved = 0;
    for (std::size_t r = 0; r < a.count; ++r) {
        const auto it = row_of.find(a.ids[r]);
        REQUIRE(it != row_of.end());
        moved += it->second != r;
        const std::size_t q = it->second;
        worst = std::max({worst, std::abs(double(a.rows[8 * r]) - plain.rows[8 * q]),
                          std::abs(double(a.rows[8 * r + 1]) - plain.rows[8 * q + 1])});
    }
    INFO(moved << " of 240 particles in another slot; worst position difference " << worst << " m");
    CHECK(moved > 0);
    CHECK(worst < 1e-3 * pc.h);
}

// Solenthaler & Pajarola 2008 (docs/kernels.md "Multi-fluid interfaces"): with the mass-density
// sum rho_i = sum_j m_j W_ij a light particle beside heavy ones sums too much mass (and a heavy
// one too little), so the interface pushes itself apart before anything moves; the number
// density delta_i = sum_j W_ij (rho_i = m_i delta_i) sees no contrast. A flat interface, heavy
// over light (unstable, but nothing seeds the instability within 0.1 s), the first 0.1 s,
// watchdog off, against the same tank of one density (ratio 1: the lattice settling under
// gravity from theta = 1, p = 0). Measured (docs/accuracy.md "Multi-fluid interfaces"):
//                     ratio 1   ratio 2: number / mass     ratio 10: number / mass
//   peak, 0.1 s       0.43      0.46 / 2.90 m/s             1.34 / 397 m/s (blew up)
//   gap, spacings     0.989     0.998 / 1.368               1.034 / -
//   |rho/rho0 - 1|    0.4 %     0.26 % / 12.7 %             0.19 % / 1399 %
// The number density's larger kick at ratio 10 is the settling itself: one c0 for both fluids
// makes the light layer a softer spring under a heavier load (Tait stiffness rho0_l c0^2), and a
// mass M = rho_h D on a spring rho_l c0^2 / D rings at g D / c0 sqrt(rho_h / rho_l): sqrt(ratio)
// x the one-density kick (1.37 at ratio 10 against 1.34 measured). Bounds: the number density's
// kick within 1.25 sqrt(ratio) x the one-density kick, its gap within 5 % of a spacing and its
// interface density within 1 %; the mass density shows the gap (> 1.2 spacings, or it blows up)
// and the density error (> 10 %), so the measure can see what it is meant to; the rest-volume
// sum, the default, is the number density for these particles (one rest volume V0_lat for both
// fluids): within 1e-3 relative.
TEST_CASE("wcsph: the number density has no spurious gap at a density contrast", "[sph][physics][wcsph]") {
    const double ratio = GENERATE(2.0, 10.0);
    LayerCase c;
    c.watchdog = false;
    c.ratio = 1.0;
    static const Layers base = layers(c);   // once for both sections
    c.ratio = ratio;
    const Layers num = layers(c);
    c.sum = DensitySum::MassDensity;
    const Layers mass = layers(c);
    c.sum = DensitySum::RestVolume;
    const Layers vol = ratio > 5 ? layers(c) : num;   // the largest contrast only (test time)
    INFO("ratio " << ratio << ", " << num.interface << " interface particles");
    INFO("one density:    " << base);
    INFO("number density: " << num);
    INFO("rest volume:    " << vol);
    INFO("mass density:   " << mass);
    REQUIRE(num.interface == 40);   // two full rows of 20
    CHECK_FALSE(num.blowup);
    CHECK(num.kick < 1.25 * std::sqrt(ratio) * base.kick);
    CHECK(std::abs(num.gap - 1.0) < 0.05);
    CHECK(num.rho_err < 0.01);
    CHECK((mass.blowup || mass.gap > 1.2));
    CHECK(mass.rho_err > 0.1);
    CHECK(mass.kick > 5 * base.kick);
    CHECK(std::abs(vol.kick - num.kick) < 1e-3 * num.kick);
    CHECK(std::abs(vol.gap - num.gap) < 1e-3);
}

// The sinking itself, seeded by the step, in the number density (watchdog on). Measured:
// ratio 2 crosses at 1.0 s (the Müller mode's test with interface tension and viscosity 2:
// 1.33 s), ratio 10 at 0.58 s. Bounds: crossed within 1.1 s (ratio 2) and 0.7 s (ratio 10):
// linear Rayleigh-Taylor growth sqrt(A g k), A = (r - 1)/(r + 1), k = 2 pi / 0.8 m, is 5.1 /s and
// 7.9 /s, so the times should shrink about as 1/sqrt(A) (1.57x; measured 1.7x); the heavy centroid
// ends below the light one by more than 0.03 m (measured 0.047 m at 1.17 s, 0.106 m at 0.75 s); the peak speed stays
// below 5 m/s (measured 1.1, 3.0: heavy particles fall up to 0.32 m, sqrt(2 g 0.32) = 2.5 m/s,
// and a light particle in the heavy fluid is buoyed at up to (r - 1) g); no watchdog report.
TEST_CASE("wcsph: a heavy fluid sinks through a light one in the number density", "[sph][physics][wcsph][slow]") {
    const double ratio = GENERATE(2.0, 10.0);
    LayerCase c;
    c.ratio = ratio;
    c.seed = true;
    c.frames = ratio > 5 ? 45 : 70;
    const Layers num = layers(c);
    INFO("ratio " << ratio << ": " << num);
    CHECK_FALSE(num.blowup);
    CHECK(num.crossed > 0);
    CHECK(num.crossed <= (ratio > 5 ? 0.7 : 1.1));
    CHECK(num.separation > 0.03);
    CHECK(num.peak < 5.0);
}

// The stable way up, light on top, flat, number density, 0.75 s. Measured (ratio 2 / 10):
// peak speed 0.34 / 0.40 m/s in the first frames (the lattice settling from p = 0), 0.046 /
// 0.082 m/s at the end (the one-fluid pool: 0.032 m/s after 2 s), the centroids 0.1582 /
// 0.1590 m apart (0.16 at the start: the column settles), the gap 0.999 / 1.014 spacings,
// interface drift 1.09 / 0.90 spacings. Bounds: the pool's calm, final speed < 0.15 m/s; separation within 4 mm of
// 0.16 m; gap within 5 % of a spacing; no interface particle moves more than 2 spacings (no
// mixing; the lattice shifts ~1 spacing as it settles).
TEST_CASE("wcsph: two fluids stacked light on top stay at rest in the number density", "[sph][physics][wcsph][slow]") {
    const double ratio = GENERATE(2.0, 10.0);
    LayerCase c;
    c.ratio = ratio;
    c.heavy_on_top = false;
    c.frames = 45;
    const Layers num = layers(c);
    INFO("ratio " << ratio << ": " << num);
    CHECK_FALSE(num.blowup);
    CHECK(num.final_speed < 0.15);
    CHECK(std::abs(num.separation - 0.16) < 0.004);
    CHECK(std::abs(num.gap - 1.0) < 0.05);
    CHECK(num.drift < 2.0);
}
