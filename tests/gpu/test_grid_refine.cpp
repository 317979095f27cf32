// Projection by increments (grid.pressure_refinements, MAC layout; docs/kernels.md "Projection
// by increments"): the GPU rounds against the double reference of the same rounds
// (reference::mac_project with rounds), the dispatches they record, and the property they are
// for: a cold multigrid projection's divergence falls below the float floor of one solve.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"
#include "reference/grid_multigrid.hpp"
#include "slosh/simulation.hpp"
#include "support/simulation.hpp"

using namespace slosh;
using reference::Plane;
using test::plane_of;
using test::random_plane;
using test::to_float;

namespace {

// The unit square (h = 1/N) on the MAC layout, open or with a box and a circle (the multigrid
// tests' domains).
GridConfig mac_domain(int W, int H, bool obstacles, Solver solver, int iterations, int rounds) {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);
    g.layout = GridLayout::Mac;
    g.width = W;
    g.height = H;
    g.cell_size = 1.0f / float(std::max(W, H));
    g.solver = solver;
    g.pressure_iterations = iterations;
    g.pressure_refinements = rounds;
    g.emitters = {test::dormant_force()};
    if (obstacles) {
        Obstacle box;
        box.min = {0.25f, 0.20f};
        box.max = {0.42f, 0.55f};
        Obstacle c;
        c.shape = Obstacle::Shape::Circle;
        c.center = {0.68f, 0.55f};
        c.radius = 0.17f;
        g.obstacles = {box, c};
    }
    return g;
}

// A smooth face velocity (test_grid_multigrid.cpp's low modes at the face positions: u(i, j)
// at (i h, (j - 1/2) h), v(i, j) at ((i - 1/2) h, j h)), solid faces 0, rounded to float.
void low_mode_faces(const reference::Grid<double>& g, Plane<double>& u, Plane<double>& v) {
    const double pi = std::acos(-1.0);
    u.assign(std::size_t(g.cells()), 0.0);
    v.assign(std::size_t(g.cells()), 0.0);
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            double x = i * g.h, y = (j - 0.5) * g.h;
            u[c] = double(float(std::sin(pi * x) * (1.0 + std::cos(pi * y)) + 0.3 * std::sin(2 * pi * x)));
            x = (i - 0.5) * g.h;
            y = j * g.h;
            v[c] = double(float(std::sin(pi * y) * std::cos(2 * pi * x) - 0.5 * std::sin(pi * y)));
        }
    reference::mac_zero_solid_faces(g, u, v);
}

// ||D u|| over the fluid cells, in double.
double div_norm(const reference::Grid<double>& g, const Plane<double>& u, const Plane<double>& v) {
    Plane<double> d;
    reference::mac_divergence(g, u, v, d);
    double s = 0;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            if (!g.is_solid(i, j)) s += d[std::size_t(g.idx(i, j))] * d[std::size_t(g.idx(i, j))];
    return std::sqrt(s);
}

double max_abs(const Plane<double>& x) {
    double m = 0;
    for (double a : x) m = std::max(m, std::abs(a));
    return m;
}

double max_diff(const Plane<double>& a, const Plane<double>& b) {
    double m = 0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
}

double rel_l2(const Plane<double>& a, const Plane<double>& b, const Plane<double>& c, const Plane<double>& d) {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        num += (a[k] - c[k]) * (a[k] - c[k]) + (b[k] - d[k]) * (b[k] - d[k]);
        den += c[k] * c[k] + d[k] * d[k];
    }
    return std::sqrt(num / den);
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "mac projection by increments matches the reference rounds, warm, with obstacles",
                 "[kernels][grid][mac][refine]") {
    // 40x36 with a box and a circle: multigrid (level 0 in dispatches, the rest in the tail)
    // and Jacobi (the correction's ping-pong); the first round warm from a random pressure.
    const Solver solver = GENERATE(Solver::Multigrid, Solver::Jacobi);
    const int iterations = solver == Solver::Multigrid ? 2 : 13;
    GridConfig cfg = mac_domain(40, 36, true, solver, iterations, 3);
    cfg.pressure_warm_start = true;
    const reference::Grid<double> g(cfg);
    grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
    std::mt19937 rng(11);
    Plane<double> u0 = random_plane(g, rng, -1, 1), v0 = random_plane(g, rng, -1, 1);
    for (double* x : {u0.data(), v0.data()})
        for (std::size_t k = 0; k < u0.size(); ++k) x[k] = double(float(x[k]));
    reference::mac_zero_solid_faces(g, u0, v0);
    Plane<double> p0 = random_plane(g, rng, -0.01, 0.01);
    for (double& x : p0) x = double(float(x));
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    fluid.upload(grid::FieldId::Pressure, to_float({&p0}));   // the second projection's (warm start)
    run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0, 1); });
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const Plane<double> gp = plane_of(fluid.download(grid::FieldId::Pressure), 0, g.cells());

    Plane<double> u = u0, v = v0, p = p0;
    reference::mac_project(g, u, v, iterations, solver, &p, 3);
    const double scale = std::max(max_abs(u0), max_abs(v0));
    const double du = test::max_diff(vel, 0, u), dv = test::max_diff(vel, 1, v), dp = max_diff(gp, p);
    // p is fixed only up to a constant (Neumann everywhere): the offset float and double drift
    // apart by is left out of the comparison.
    double offset = 0;
    int cells = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) {
            offset += gp[std::size_t(c)] - p[std::size_t(c)];
            ++cells;
        }
    offset /= cells;
    double dp0 = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) dp0 = std::max(dp0, std::abs(gp[std::size_t(c)] - p[std::size_t(c)] - offset));
    INFO("solver " << (solver == Solver::Multigrid ? "multigrid" : "jacobi") << ", p offset " << offset << ", max |gpu - ref - offset| " << dp0);
    INFO("max |gpu - ref|: u " << du << ", v " << dv << " (of " << scale << "), p " << dp << " (of " << max_abs(p) << ")");
    CHECK(du <= 2e-5 * scale);
    CHECK(dv <= 2e-5 * scale);
    CHECK(dp0 <= 2e-5 * max_abs(p));
    // The rounds did act: the pressure is not the first round's alone.
    Plane<double> u1 = u0, v1 = v0, p1 = p0;
    reference::mac_project(g, u1, v1, iterations, solver, &p1, 1);
    CHECK(max_diff(p1, p) > 1e-3 * max_abs(p));
    CHECK(first_bad_tag() == gpu::StatusHeader{}.first_tag);
}

TEST_CASE_METHOD(test::GpuFixture, "mac projection by increments records its rounds' dispatches", "[grid][mac][refine]") {
    // Each round: the divergence, the solve (c V-cycles), the gradient (which also adds e to p).
    for (int rounds : {1, 2, 4}) {
        const GridConfig cfg = mac_domain(128, 128, true, Solver::Multigrid, 2, rounds);
        grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
        gpu::Recorder dry = gpu::Recorder::dry();
        fluid.record_project(dry, 0);
        CHECK(int(dry.dispatch_count()) == rounds * (2 + 2 * fluid.multigrid()->dispatches_per_cycle()));
        CHECK(int(dry.passes().size()) == 3 * rounds);
    }
    // A config built in code gets the schema's rule.
    GridConfig collocated = mac_domain(16, 16, false, Solver::Multigrid, 2, 2);
    collocated.layout = GridLayout::Collocated;
    CHECK_THROWS_AS(grid::GridFluid(*ctx, collocated, 0.01f, {}), std::invalid_argument);
}

TEST_CASE_METHOD(test::GpuFixture, "a cold mac projection by increments falls below the float floor of one solve",
                 "[grid][mac][refine]") {
    // 256^2 with a box and a circle, a low-mode field, cold multigrid: one solve of 8 V-cycles
    // stops at the float floor of p (its rounding, eps |p|, times up to 8/h^2: ~1e-4 of the
    // input's divergence here); 4 rounds of 2 cycles, the same 8 cycles, carry that rounding away.
    const int N = 256;
    const GridConfig one = mac_domain(N, N, true, Solver::Multigrid, 8, 1);
    const GridConfig inc = mac_domain(N, N, true, Solver::Multigrid, 2, 4);
    const reference::Grid<double> g(one);
    Plane<double> u0, v0;
    low_mode_faces(g, u0, v0);
    const double d0 = div_norm(g, u0, v0);
    auto project = [&](const GridConfig& cfg, Plane<double>& u, Plane<double>& v) {
        grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
        fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
        run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0); });
        const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
        u = plane_of(vel, 0, g.cells());
        v = plane_of(vel, 1, g.cells());
        return div_norm(g, u, v) / d0;
    };
    Plane<double> u1, v1, ur, vr;
    const double single = project(one, u1, v1), refined = project(inc, ur, vr);
    // The converged projection in double (30 cycles).
    Plane<double> uc = u0, vc = v0;
    reference::mac_project(g, uc, vc, 30, Solver::Multigrid);
    const double converged = div_norm(g, uc, vc) / d0;
    const double err_single = rel_l2(u1, v1, uc, vc), err_refined = rel_l2(ur, vr, uc, vc);
    INFO("divergence left: one solve of 8 cycles " << single << ", 4 rounds of 2 " << refined << ", converged (double) "
                                                  << converged << "; velocity error vs converged " << err_single << ", "
                                                  << err_refined);
    // Measured (lavapipe, 2026-12-16): one solve 1.06e-4, 4 x 2 cycles 2.5e-7; velocity error
    // against the converged double projection 1.0e-5 and 1.9e-7.
    CHECK(single >= 5e-5);               // the floor of one float solve
    CHECK(refined <= 1e-6);              // two orders below it (the faces' own rounding: ~eps |u| / h)
    CHECK(refined <= 0.01 * single);
    CHECK(err_refined <= 1e-6);          // the converged double projection, to float's reach
    CHECK(err_single >= 10 * err_refined);
    CHECK(converged <= 1e-9);
}

TEST_CASE_METHOD(test::GpuFixture, "a stepping mac scene with increments runs every round and counts them in its statistics",
                 "[grid][mac][refine][stats]") {
    GridConfig domain = mac_domain(32, 32, true, Solver::Multigrid, 2, 3);
    domain.pressure_warm_start = true;
    const auto sim = test::start_with_stats(test::smoke_scene("increments", domain, {0.15f, 0.5f}));
    const std::vector<std::string> passes = sim->step_passes();
    CHECK(std::count(passes.begin(), passes.end(), "pressure") == 2 * 3);   // two projections, three rounds each
    for (int f = 0; f < 4; ++f) {
        REQUIRE(sim->advance(false));
        (void)sim->snapshot();
        const std::optional<FrameStats> s = test::last_frame_stats(*sim);
        REQUIRE(s);
        CHECK(s->pressure_solves == 2);
        CHECK(s->pressure_iterations == 2 * 2 * 3);
        CHECK(s->grid_max_speed > 0);
    }
    CHECK_FALSE(sim->blowup());
    test::check_validation(*sim);
}
