// The sharper advection schemes (grid.advection, grid.interpolation, layers[].conserve) against
// physics: a sharp dye shape carried once round by a rigid rotation, the limiter's bound (no
// new extrema), and the convergence order on a smooth profile. The cell-by-cell comparison with
// the CPU reference is in gpu/test_grid_kernels.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "support/analytic.hpp"
#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_reference.hpp"

using namespace slosh;
using reference::Plane;
using test::dormant_force;
using test::plane_of;
using test::to_float;

namespace {

const char* scheme_name(Advection a, Interpolation i) {
    static const char* names[3][2] = {{"semi_lagrangian/linear", "semi_lagrangian/monotone_cubic"},
                                      {"maccormack/linear", "maccormack/monotone_cubic"},
                                      {"bfecc/linear", "bfecc/monotone_cubic"}};
    return names[int(a)][int(i)];
}

// Zalesak's slotted disc (Zalesak 1979): radius 0.15 m at (0.5, 0.75), a slot 0.05 m wide
// cut up from its bottom to y = 0.85; 1 inside, 0 outside, sampled at the cell centres.
bool in_slotted_disc(glm::dvec2 p) {
    const glm::dvec2 d = p - glm::dvec2(0.5, 0.75);
    const bool disc = d.x * d.x + d.y * d.y <= 0.15 * 0.15;
    const bool slot = std::abs(p.x - 0.5) <= 0.025 && p.y <= 0.85;
    return disc && !slot;
}

struct RotationResult {
    double loss;    // (M0 - M) / M0 over the fluid cells
    double l1;      // sum |phi - phi_exact| / sum phi_exact
    int band;       // cells with 0.05 < phi < 0.95: the smeared interface
    double slot;    // mean phi over the slot's inner cells / mean over the disc's inner cells (0 exact,
                    // 1 when the thin feature has filled in to the disc's level)
    double lo, hi;  // extrema of phi
    double radius;  // the dye centroid's distance from the rotation centre, m
    double radius0; // the same at the start (0.255: the slot takes mass from the inner side)
};

// One full turn (omega = 2 pi rad/s, T = 1 s) of the slotted disc on n^2 cells of a 1 m box, at
// CFL `cfl` measured at r = 0.5 m: u = -omega (y - 0.5), v = omega (x - 0.5) at the cell centres
// (at the faces with the MAC layout).
RotationResult rotate_once(test::GpuFixture& fx, int n, double cfl, Advection a, Interpolation i, bool conserve,
                           Backtrace trace = Backtrace::Euler, GridLayout layout = GridLayout::Collocated) {
    GridConfig cfg;
    cfg.layout = layout;
    cfg.backtrace = trace;
    cfg.width = cfg.height = n;
    cfg.emitters = {dormant_force()};
    cfg.advection = a;
    cfg.interpolation = i;
    cfg.layers = {{"a", {1, 1, 1}, 0.0f}};
    cfg.layers[0].conserve = conserve;
    const reference::Grid<double> g(cfg);
    const double omega = 2 * std::numbers::pi, h = 1.0 / n;
    const int steps = int(std::ceil(omega * 0.5 / (cfl * h)));   // dt = 1 s / steps <= cfl h / (omega 0.5 m)
    const double dt = 1.0 / steps;
    auto fu = [&](glm::dvec2 p) { return -omega * (p.y - 0.5); };
    auto fv = [&](glm::dvec2 p) { return omega * (p.x - 0.5); };
    const auto [u, v] = layout == GridLayout::Mac ? analytic::sample_faces(g, fu, fv)
                                                  : std::pair{analytic::sample(g, fu), analytic::sample(g, fv)};
    const Plane<double> phi0 = analytic::sample(g, [&](glm::dvec2 p) { return in_slotted_disc(p) ? 1.0 : 0.0; });
    grid::GridFluid fluid(*fx.ctx, cfg, float(dt), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u, &v}));
    fluid.upload(grid::FieldId::Dye, to_float({&phi0}));
    fx.run([&](gpu::Recorder& rec) {
        for (int k = 0; k < steps; ++k) fluid.record_advect(rec, grid::FieldId::Dye);
    });
    const Plane<double> phi = plane_of(fluid.download(grid::FieldId::Dye), 0, g.cells());
    RotationResult r{};
    const double m0 = reference::fluid_sum(g, phi0);
    r.loss = (m0 - reference::fluid_sum(g, phi)) / m0;
    double err = 0, slot = 0, disc = 0, mx = 0, my = 0, m = 0;
    int slot_cells = 0, disc_cells = 0;
    r.lo = INFINITY;
    r.hi = -INFINITY;
    for (int j = 1; j <= n; ++j)
        for (int ii = 1; ii <= n; ++ii) {
            const auto c = std::size_t(g.idx(ii, j));
            err += std::abs(phi[c] - phi0[c]);
            r.band += phi[c] > 0.05 && phi[c] < 0.95;
            r.lo = std::min(r.lo, phi[c]);
            r.hi = std::max(r.hi, phi[c]);
            const glm::dvec2 p = analytic::cell_centre(g, ii, j);
            mx += phi[c] * p.x;
            my += phi[c] * p.y;
            m += phi[c];
            if (std::abs(p.x - 0.5) <= 0.025 - h && p.y >= 0.62 && p.y <= 0.85 - h) {
                slot += phi[c];
                ++slot_cells;
            }
            const glm::dvec2 d = p - glm::dvec2(0.5, 0.75);
            if (std::sqrt(d.x * d.x + d.y * d.y) <= 0.15 - 3 * h && (std::abs(p.x - 0.5) >= 0.025 + 3 * h || p.y >= 0.85 + 3 * h)) {
                disc += phi[c];
                ++disc_cells;
            }
        }
    r.l1 = err / m0;
    r.radius = std::hypot(mx / m - 0.5, my / m - 0.5);
    mx = my = m = 0;
    for (int j = 1; j <= n; ++j)
        for (int ii = 1; ii <= n; ++ii) {
            const double w = phi0[std::size_t(g.idx(ii, j))];
            const glm::dvec2 p = analytic::cell_centre(g, ii, j);
            mx += w * p.x;
            my += w * p.y;
            m += w;
        }
    r.radius0 = std::hypot(mx / m - 0.5, my / m - 0.5);
    r.slot = (slot / std::max(1, slot_cells)) / std::max(1e-12, disc / std::max(1, disc_cells));
    return r;
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "a slotted disc carried once round: MacCormack and BFECC keep it sharper, conserve keeps its total",
                 "[physics][grid][advection][slow]") {
    // 128^2 at CFL 0.5 (805 steps, ~10 s on lavapipe: [slow]). Stam's scheme is the baseline
    // measured in the same run.
    const RotationResult sl = rotate_once(*this, 128, 0.5, Advection::SemiLagrangian, Interpolation::Linear, false);
    const RotationResult mc = rotate_once(*this, 128, 0.5, Advection::MacCormack, Interpolation::Linear, false);
    const RotationResult mcc = rotate_once(*this, 128, 0.5, Advection::MacCormack, Interpolation::Linear, true);
    const RotationResult bfc = rotate_once(*this, 128, 0.5, Advection::Bfecc, Interpolation::Linear, true);
    std::ostringstream summary;
    for (const auto& [name, r] : {std::pair{"semi_lagrangian", sl}, std::pair{"maccormack", mc},
                                  std::pair{"maccormack+conserve", mcc}, std::pair{"bfecc+conserve", bfc}})
        summary << name << ": loss " << r.loss << ", L1 " << r.l1 << ", band " << r.band << " cells, slot fill " << r.slot
                << ", range [" << r.lo << ", " << r.hi << "]\n";
    INFO(summary.str());
    // Stam's scheme loses dye over the turn (4.3 % measured; the issue measured 5.7 %): the
    // baseline is real. Its slot has filled in above the disc's level (1.13 measured).
    CHECK(sl.loss > 0.02);
    CHECK(sl.slot > 0.8);
    // The conservative option keeps the total within 1 % (float sums: ~1e-6 measured).
    CHECK(std::abs(mcc.loss) < 0.01);
    CHECK(std::abs(bfc.loss) < 0.01);
    // Sharper: MacCormack's L1 error is 0.61 of Stam's and its smeared band 0.52 of it
    // (bounds 0.75 and 0.65); BFECC's 0.46 and 0.46 (bounds 0.6, 0.6), and BFECC keeps the 0.05 m
    // slot visible (filled to 0.49 of the disc's level, bound 0.6; MacCormack 0.75).
    CHECK(mc.l1 < 0.75 * sl.l1);
    CHECK(mc.band < 0.65 * sl.band);
    CHECK(mcc.l1 < 0.75 * sl.l1);
    CHECK(bfc.l1 < 0.6 * sl.l1);
    CHECK(bfc.band < 0.6 * sl.band);
    CHECK(bfc.slot < 0.6);
    // The limiter: no value outside the initial [0, 1] (float rounding only).
    CHECK(mc.lo > -1e-6);
    CHECK(mc.hi < 1.0 + 1e-6);
}

TEST_CASE_METHOD(test::GpuFixture, "the RK2 back-trace keeps a rotating shape on its circle, where Euler's spirals it inwards",
                 "[physics][grid][advection]") {
    // An Euler back-trace through a rigid rotation lands at radius r sqrt(1 + (omega dt)^2): each
    // step samples from further out, so the shape drifts inwards by r (omega dt)^2 / 2 a step,
    // 0.0122 m (0.78 cells) over one turn on 64^2 at CFL 0.5 (403 steps). The midpoint rule's
    // radius is r sqrt(1 + (omega dt)^4 / 4): no drift to this order (docs/kernels.md "Back-trace").
    // ~3 s on lavapipe.
    const int n = 64;
    const double h = 1.0 / n;
    const RotationResult euler = rotate_once(*this, n, 0.5, Advection::SemiLagrangian, Interpolation::Linear, false);
    const RotationResult rk2 =
        rotate_once(*this, n, 0.5, Advection::SemiLagrangian, Interpolation::Linear, false, Backtrace::Rk2);
    const RotationResult bfecc = rotate_once(*this, n, 0.5, Advection::Bfecc, Interpolation::Linear, true);
    const RotationResult bfecc_rk2 =
        rotate_once(*this, n, 0.5, Advection::Bfecc, Interpolation::Linear, true, Backtrace::Rk2);
    INFO("centroid radius (start " << euler.radius0 << "): Euler " << euler.radius << ", RK2 " << rk2.radius
                                   << ", BFECC " << bfecc.radius << ", BFECC+RK2 " << bfecc_rk2.radius << "; L1 Euler "
                                   << euler.l1 << ", RK2 " << rk2.l1 << ", BFECC " << bfecc.l1 << ", BFECC+RK2 "
                                   << bfecc_rk2.l1 << "; loss Euler " << euler.loss << ", RK2 " << rk2.loss);
    const double predicted = euler.radius0 * (1 - std::exp(-403 * 0.5 * std::pow(2 * std::numbers::pi / 403, 2)));
    // Euler's inward drift is the trace's (0.62 cells measured against 0.78 predicted: the
    // smearing spreads the mass both ways); the midpoint rule leaves < 0.1 cells (0.03 measured).
    CHECK(euler.radius0 - euler.radius > 0.6 * predicted);
    CHECK(euler.radius0 - euler.radius < 1.2 * predicted);
    CHECK(std::abs(rk2.radius - rk2.radius0) < 0.1 * h);
    // BFECC's forward-backward error estimate corrects the Euler map's own error too (drift 0.05
    // cells measured), so RK2 changes little there; both stay within 0.1 cells.
    CHECK(std::abs(bfecc.radius - bfecc.radius0) < 0.1 * h);
    CHECK(std::abs(bfecc_rk2.radius - bfecc_rk2.radius0) < 0.1 * h);
    // The trace map's area change: Euler's det 1 + (omega dt)^2 loses mass each step (6.5 %
    // measured), the midpoint's 1 + (omega dt)^4 / 4 none: what is left is the bilinear
    // interpolant's own error (+2.3 % measured).
    CHECK(std::abs(rk2.loss) < 0.5 * euler.loss);
}

TEST_CASE_METHOD(test::GpuFixture, "on the MAC layout the monotone cubic keeps a rotating slotted disc sharper than bilinear, as on the collocated",
                 "[physics][grid][advection][mac]") {
    // One turn of the slotted disc, semi-Lagrangian on 64^2 at CFL 0.5 (403 steps), each
    // interpolant on each layout. The rotation is linear, so both layouts' traces see the exact
    // velocity away from the walls (the MAC faces' bilinear mean at a cell centre is exact too):
    // the MAC dye must come out as the collocated one where it stays clear of the walls, and the
    // cubic's gain over bilinear with it. ~3 s on lavapipe.
    const int n = 64;
    auto turn = [&](Interpolation i, GridLayout l) {
        return rotate_once(*this, n, 0.5, Advection::SemiLagrangian, i, false, Backtrace::Euler, l);
    };
    const RotationResult mac_lin = turn(Interpolation::Linear, GridLayout::Mac);
    const RotationResult mac_cub = turn(Interpolation::MonotoneCubic, GridLayout::Mac);
    const RotationResult col_lin = turn(Interpolation::Linear, GridLayout::Collocated);
    const RotationResult col_cub = turn(Interpolation::MonotoneCubic, GridLayout::Collocated);
    std::ostringstream summary;
    for (const auto& [name, r] : {std::pair{"mac/linear", mac_lin}, std::pair{"mac/monotone_cubic", mac_cub},
                                  std::pair{"collocated/linear", col_lin}, std::pair{"collocated/monotone_cubic", col_cub}})
        summary << name << ": L1 " << r.l1 << ", band " << r.band << " cells, slot fill " << r.slot << ", loss " << r.loss
                << ", range [" << r.lo << ", " << r.hi << "]\n";
    INFO(summary.str());
    // Sharper on MAC: the cubic's L1 error is 0.73 of bilinear's, its smeared band 0.37 of it and
    // its peak 0.98 against 0.43 (measured; bounds 0.8, 0.45, 0.9 and 0.5). At 64^2 the Euler
    // trace's inward drift is most of what is left of the L1.
    CHECK(mac_cub.l1 < 0.8 * mac_lin.l1);
    CHECK(mac_cub.band < 0.45 * mac_lin.band);
    CHECK(mac_cub.hi > 0.9);
    CHECK(mac_lin.hi < 0.5);
    // The limiter: no value outside the initial [0, 1] (float rounding only).
    CHECK(mac_cub.lo > -1e-6);
    CHECK(mac_cub.hi < 1.0 + 1e-6);
    // The layouts agree: the cubic's dye to float rounding (the same L1 to 6 digits measured);
    // bilinear's smeared tail reaches the lid, where the MAC wall faces hold no normal flow and
    // the collocated wall cells do: 1.3 % apart in L1 (measured; bound 3 %).
    CHECK(std::abs(mac_cub.l1 - col_cub.l1) < 1e-3 * col_cub.l1);
    CHECK(std::abs(mac_lin.l1 - col_lin.l1) < 0.03 * col_lin.l1);
}

TEST_CASE_METHOD(test::GpuFixture, "the limiter keeps every value within its back trace's neighbourhood", "[physics][grid][advection]") {
    const Advection a = GENERATE(Advection::MacCormack, Advection::Bfecc);
    const Interpolation interp = GENERATE(Interpolation::Linear, Interpolation::MonotoneCubic);
    INFO(scheme_name(a, interp));
    // A rough field (uniform noise, worst case for overshoot) moved by a random velocity of up to
    // 2 cells a step, on 37x29 cells with a box and a circle.
    GridConfig cfg;
    cfg.width = 37;
    cfg.height = 29;
    cfg.cell_size = 1.0f / 29.0f;
    cfg.emitters = {dormant_force()};
    cfg.advection = a;
    cfg.interpolation = interp;
    cfg.layers = {{"a", {1, 1, 1}, 0.0f}};
    Obstacle box;
    box.min = {0.3f, 0.25f};
    box.max = {0.5f, 0.6f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.95f, 0.55f};
    circle.radius = 0.15f;
    cfg.obstacles = {box, circle};
    const reference::Grid<double> g(cfg);
    std::mt19937 rng(21);
    const float dt = 0.02f, h = float(g.h);
    const Plane<double> u = test::random_plane(g, rng, -2 * h / dt, 2 * h / dt);
    const Plane<double> v = test::random_plane(g, rng, -2 * h / dt, 2 * h / dt);
    const Plane<double> phi0 = test::random_plane(g, rng, 0.0, 1.0);
    grid::GridFluid fluid(*ctx, cfg, dt, {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u, &v}));
    fluid.upload(grid::FieldId::Dye, to_float({&phi0}));
    run([&](gpu::Recorder& rec) { fluid.record_advect(rec, grid::FieldId::Dye); });
    const Plane<double> phi = plane_of(fluid.download(grid::FieldId::Dye), 0, g.cells());
    const std::vector<float> phi0f = to_float({&phi0});
    int checked = 0, outside = 0, skipped = 0;
    double worst = 0;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            if (g.solid[std::size_t(c)]) continue;
            // The back trace as the kernel computes it, in float.
            const float x = std::clamp(float(i) - dt * float(u[std::size_t(c)]) / h, 0.5f, float(g.W) + 0.5f);
            const float y = std::clamp(float(j) - dt * float(v[std::size_t(c)]) / h, 0.5f, float(g.H) + 0.5f);
            // Skip traces within 1e-4 cells of a cell line: the GPU may round them to the other side.
            if (std::abs(x - std::round(x)) < 1e-4f || std::abs(y - std::round(y)) < 1e-4f) {
                ++skipped;
                continue;
            }
            const int i0 = int(std::floor(x)), j0 = int(std::floor(y));
            double lo = INFINITY, hi = -INFINITY;
            for (int dj = 0; dj < 2; ++dj)
                for (int di = 0; di < 2; ++di) {
                    const int n = g.idx(i0 + di, j0 + dj);
                    if (g.solid[std::size_t(n)]) continue;
                    lo = std::min(lo, double(phi0f[std::size_t(n)]));
                    hi = std::max(hi, double(phi0f[std::size_t(n)]));
                }
            if (lo > hi) lo = hi = double(phi0f[std::size_t(c)]);   // no fluid tap: the cell keeps its value
            const double over = std::max(lo - phi[std::size_t(c)], phi[std::size_t(c)] - hi);
            worst = std::max(worst, over);
            outside += over > 1e-6;
            ++checked;
        }
    INFO("checked " << checked << " cells, skipped " << skipped << ", worst excursion " << worst);
    CHECK(checked > 800);
    CHECK(skipped < 10);
    CHECK(outside == 0);
}

TEST_CASE_METHOD(test::GpuFixture, "convergence order on a smooth profile: semi-Lagrangian first, MacCormack second",
                 "[physics][grid][advection]") {
    // A Gaussian (s = 0.08 m) translated by a uniform (1, 0.6) m/s for 0.25 s at a fixed CFL of 0.5
    // in x (0.3 in y) on 32^2, 64^2, 128^2: the traces are exact, so the error is the
    // interpolation's. At fixed CFL Stam's bilinear scheme adds a diffusion ~ h^2 / dt ~ h (first
    // order); MacCormack cancels the leading term (second order; Selle et al. 2008).
    const Advection a = GENERATE(Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc);
    std::vector<double> err;
    for (int n : {32, 64, 128}) {
        GridConfig cfg;
        cfg.width = cfg.height = n;
        cfg.emitters = {dormant_force()};
        cfg.advection = a;
        cfg.layers = {{"a", {1, 1, 1}, 0.0f}};
        const reference::Grid<double> g(cfg);
        const double h = 1.0 / n, dt = 0.5 * h, T = 0.25;
        const int steps = int(std::lround(T / dt));
        const glm::dvec2 vel{1.0, 0.6}, c0{0.35, 0.4};
        auto gauss = [&](glm::dvec2 p, glm::dvec2 c) {
            const glm::dvec2 d = p - c;
            return std::exp(-(d.x * d.x + d.y * d.y) / (2 * 0.08 * 0.08));
        };
        const Plane<double> u = analytic::sample(g, [&](glm::dvec2) { return vel.x; });
        const Plane<double> v = analytic::sample(g, [&](glm::dvec2) { return vel.y; });
        const Plane<double> phi0 = analytic::sample(g, [&](glm::dvec2 p) { return gauss(p, c0); });
        const Plane<double> exact = analytic::sample(g, [&](glm::dvec2 p) { return gauss(p, c0 + T * vel); });
        grid::GridFluid fluid(*ctx, cfg, float(dt), {});
        fluid.upload(grid::FieldId::Velocity, to_float({&u, &v}));
        fluid.upload(grid::FieldId::Dye, to_float({&phi0}));
        run([&](gpu::Recorder& rec) {
            for (int k = 0; k < steps; ++k) fluid.record_advect(rec, grid::FieldId::Dye);
        });
        const Plane<double> phi = plane_of(fluid.download(grid::FieldId::Dye), 0, g.cells());
        double e = 0, m = 0;
        for (std::size_t k = 0; k < phi.size(); ++k) {
            e += std::abs(phi[k] - exact[k]);
            m += exact[k];
        }
        err.push_back(e / m);
    }
    const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
    INFO(scheme_name(a, Interpolation::Linear) << ": relative L1 errors " << err[0] << " " << err[1] << " " << err[2]
                                               << ", orders " << p1 << " " << p2);
    // Measured (finest pair): semi-Lagrangian 0.91, MacCormack 1.98, BFECC 2.24.
    if (a == Advection::SemiLagrangian) {
        CHECK(p2 > 0.75);
        CHECK(p2 < 1.3);
    } else {
        CHECK(p2 > 1.6);
        CHECK(p2 < 2.6);
    }
    CHECK(err[2] < err[1]);
}

TEST_CASE_METHOD(test::GpuFixture, "MacCormack and BFECC with a conserved layer are deterministic", "[physics][grid][advection]") {
    // The conservative correction's sums run in a fixed order: two runs of the same steps give
    // the same bits (24x20 with a box, an emitter adding dye and force, 15 whole steps).
    const Advection a = GENERATE(Advection::MacCormack, Advection::Bfecc);
    GridConfig cfg;
    cfg.width = 24;
    cfg.height = 20;
    cfg.advection = a;
    cfg.interpolation = Interpolation::MonotoneCubic;
    cfg.layers = {{"a", {1, 1, 1}, 1e-3f}, {"b", {1, 0, 0}, 0.0f}};
    cfg.layers[0].conserve = cfg.layers[1].conserve = true;
    Obstacle box;
    box.min = {0.5f, 0.3f};
    box.max = {0.7f, 0.6f};
    cfg.obstacles = {box};
    Emitter e;
    e.position = {0.25f, 0.4f};
    e.radius = 0.08f;
    e.layer = 1;
    e.rate = 3.0f;
    e.force = {4.0f, 1.0f};
    cfg.emitters = {e};
    std::vector<float> runs[2][2];
    for (auto& run_out : runs) {
        grid::GridFluid fluid(*ctx, cfg, 0.04f, {});
        run([&](gpu::Recorder& rec) {
            for (int k = 0; k < 15; ++k) fluid.record_step(rec, 0.04 * k, k);
        });
        run_out[0] = fluid.download(grid::FieldId::Dye);
        run_out[1] = fluid.download(grid::FieldId::Velocity);
    }
    double dye = 0;
    for (float x : runs[0][0]) dye += x;
    REQUIRE(dye > 1.0);   // the emitter's dye is there
    CHECK(runs[0][0] == runs[1][0]);
    CHECK(runs[0][1] == runs[1][1]);
}
