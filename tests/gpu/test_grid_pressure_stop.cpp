// grid.pressure_tolerance: the residual stop of the pressure solve (docs/kernels.md "Residual
// stop"). The GPU checks ||div - lap p|| / ||div|| every kPressureCheckSweeps sweeps (every
// V-cycle) and later dispatches return once it is met; checked against the double reference's
// solve with the same stop (reference::pressure_solve_to_tolerance), written independently.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_reference.hpp"
#include "slosh/simulation.hpp"
#include "support/simulation.hpp"

using namespace slosh;
using reference::Plane;
using test::plane_of;
using test::to_float;

namespace {

GridConfig open_box(int W, int H, Solver solver, float tolerance) {
    GridConfig g;
    g.width = W;
    g.height = H;
    g.cell_size = 1.0f / float(H);
    g.solver = solver;
    g.pressure_tolerance = tolerance;
    // Cold solves into the first projection's field, which download(Pressure) reads only
    // without warm start (with it, the second projection's).
    g.pressure_warm_start = false;
    g.emitters = {test::dormant_force()};
    return g;
}

// An eigenmode of the Neumann Laplacian, cos(pi k (i - 1/2) / W) cos(pi l (j - 1/2) / H), with
// k = W/3, l = H/3: Jacobi damps it by (cos(pi/3) + cos(pi/3)) / 2 = 1/2 a sweep (an easy
// field), red-black Gauss-Seidel faster, multigrid in a few cycles.
Plane<double> easy_divergence(const reference::Grid<double>& g) {
    const double pi = std::acos(-1.0);
    Plane<double> d(std::size_t(g.cells()), 0.0);
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            d[std::size_t(g.idx(i, j))] = std::cos(pi * (g.W / 3) * (i - 0.5) / g.W) * std::cos(pi * (g.H / 3) * (j - 0.5) / g.H);
    return d;
}

double max_abs(const Plane<double>& x) {
    double m = 0;
    for (double a : x) m = std::max(m, std::abs(a));
    return m;
}

const char* name(Solver s) {
    return s == Solver::Jacobi ? "jacobi" : s == Solver::RedBlackGaussSeidel ? "rbgs" : "multigrid";
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "a pressure tolerance stops the solve early on an easy field, as the reference does",
                 "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel, Solver::Multigrid);
    const double tol = 1e-3;
    // Odd caps: Jacobi's converged iterate must be carried to the buffer the cap ends in.
    const int cap = solver == Solver::Multigrid ? 21 : 201;
    const GridConfig cfg = open_box(48, 40, solver, float(tol));
    const reference::Grid<double> g(cfg);
    const Plane<double> b = easy_divergence(g);
    grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
    fluid.upload(grid::FieldId::Divergence, to_float({&b}));
    run([&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, cap, true); });
    const grid::GridFluid::PressureStop stop = fluid.pressure_stop(0);
    const Plane<double> p = plane_of(fluid.download(grid::FieldId::Pressure), 0, g.cells());

    Plane<double> pr;
    const int ref_used = reference::pressure_solve_to_tolerance(g, b, pr, cap, solver, tol);
    const double ratio = reference::pressure_residual_ratio(g, p, b);
    INFO(name(solver) << ": GPU used " << stop.used << " (ratio " << stop.last_ratio << " at check " << stop.checks
                      << "), reference " << ref_used << "; residual ratio of the GPU result " << ratio);
    CHECK(stop.converged);
    CHECK(stop.used == ref_used);
    CHECK(stop.used < cap);
    CHECK(stop.checks == (solver == Solver::Multigrid ? stop.used : stop.used / kPressureCheckSweeps));
    CHECK(ratio <= tol * 1.001);   // float residual against double: a rounding's slack
    CHECK(stop.last_ratio <= tol);
    // The iterate itself: the reference's, to float rounding.
    double diff = 0;
    for (std::size_t c = 0; c < p.size(); ++c) diff = std::max(diff, std::abs(p[c] - pr[c]));
    CHECK(diff <= 1e-4 * max_abs(pr));
}

// The solve's dispatches are indirect through a table of workgroup counts (grid/stoppable.hpp)
// that the converging check zeroes: after an early stop the projection's table is all zeros
// (the rest of the solve launched nothing), after a solve that ran to its cap it holds every
// distinct count the solve used, each the kernels' own ceil(threads / local size); the next
// solve restores it and stops at the same count again.
TEST_CASE_METHOD(test::GpuFixture, "a converged solve zeroes its table of workgroup counts, and the next solve restores it",
                 "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel, Solver::Multigrid);
    const int cap = solver == Solver::Multigrid ? 21 : 201;
    const GridConfig cfg = open_box(48, 40, solver, 1e-3f);
    const reference::Grid<double> g(cfg);
    const Plane<double> b = easy_divergence(g);
    grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
    fluid.upload(grid::FieldId::Divergence, to_float({&b}));
    REQUIRE(fluid.pressure_control());
    auto table = [&](int projection) {
        const std::vector<std::uint32_t> w = fluid.pressure_control()->download_as<std::uint32_t>();
        const std::size_t o = 8 + std::size_t(projection) * grid::StopTable::kSlots * 3;
        return std::vector<std::uint32_t>(w.begin() + std::ptrdiff_t(o), w.begin() + std::ptrdiff_t(o + grid::StopTable::kSlots * 3));
    };
    auto nonzero = [](const std::vector<std::uint32_t>& t) { return std::count_if(t.begin(), t.end(), [](std::uint32_t x) { return x != 0; }); };
    // 12 sweeps (2 cycles) are short of the 12 (2) that reach 1e-3 here, as no check runs at the
    // cap: the table stays as the solve wrote it.
    run([&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, solver == Solver::Multigrid ? 2 : 12, true); });
    REQUIRE_FALSE(fluid.pressure_stop(0).converged);
    const std::vector<std::uint32_t> full = table(0);
    const std::uint32_t W = std::uint32_t(cfg.width), H = std::uint32_t(cfg.height);
    // The sweeps' count: the whole grid (Jacobi) or one colour (red-black), 16 x 16 groups.
    const std::uint32_t sweep_x = solver == Solver::RedBlackGaussSeidel ? (W + 1) / 2 : W;
    bool has_sweep = false, has_final = false;
    for (std::size_t s = 0; s + 2 < full.size(); s += 3) {
        has_sweep |= full[s] == (sweep_x + 15) / 16 && full[s + 1] == (H + 15) / 16 && full[s + 2] == 1;
        has_final |= full[s] == 1 && full[s + 1] == 1 && full[s + 2] == 1;   // the check's joining pass
    }
    INFO(grid::StopTable::kSlots << " slots, " << nonzero(full) << " non-zero words");
    if (solver != Solver::Multigrid) CHECK(has_sweep);
    CHECK(has_final);
    // Converging: zeroed.
    run([&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, cap, true); });
    const grid::GridFluid::PressureStop first = fluid.pressure_stop(0);
    REQUIRE(first.converged);
    CHECK(nonzero(table(0)) == 0);
    // Again: the table was restored at the start (else nothing would run and no check would
    // meet the tolerance), the same stop.
    run([&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, cap, true); });
    const grid::GridFluid::PressureStop second = fluid.pressure_stop(0);
    CHECK(second.converged);
    CHECK(second.used == first.used);
    CHECK(second.last_ratio == first.last_ratio);
    CHECK(nonzero(table(0)) == 0);
}

TEST_CASE_METHOD(test::GpuFixture, "a pressure tolerance out of reach runs to the cap, bit for bit the fixed count", "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel, Solver::Multigrid);
    const int cap = solver == Solver::Multigrid ? 5 : 13;
    GridConfig cfg = open_box(30, 26, solver, 1e-9f);   // below float's reach
    Obstacle box;
    box.min = {0.3f, 0.3f};
    box.max = {0.5f, 0.6f};
    cfg.obstacles = {box};
    const reference::Grid<double> g(cfg);
    const Plane<double> b = easy_divergence(g);
    GridConfig fixed_cfg = cfg;
    fixed_cfg.pressure_tolerance = 0;
    grid::GridFluid fluid(*ctx, cfg, 0.01f, {}), fixed(*ctx, fixed_cfg, 0.01f, {});
    for (grid::GridFluid* f : {&fluid, &fixed}) {
        f->upload(grid::FieldId::Divergence, to_float({&b}));
        run([&](gpu::Recorder& rec) { f->record_pressure_solve(rec, cap, true); });
    }
    const grid::GridFluid::PressureStop stop = fluid.pressure_stop(0);
    CHECK_FALSE(stop.converged);
    CHECK(stop.used == cap);
    const int checks = solver == Solver::Multigrid ? cap - 1 : (cap - 1) / kPressureCheckSweeps;
    CHECK(stop.checks == checks);
    CHECK(stop.last_ratio > 1e-9f);
    CHECK(fluid.download(grid::FieldId::Pressure) == fixed.download(grid::FieldId::Pressure));
    // The command buffer is fixed: the checks add two dispatches each, nothing else changes.
    gpu::Recorder a = gpu::Recorder::dry(), c = gpu::Recorder::dry();
    a.pass("pressure");
    c.pass("pressure");
    fluid.record_pressure_solve(a, cap, true);
    fixed.record_pressure_solve(c, cap, true);
    CHECK(a.dispatch_count() == c.dispatch_count() + 2 * std::uint32_t(checks));
    // Without a tolerance no control words exist.
    CHECK(fixed.pressure_stop(0).used == 0);
}

TEST_CASE_METHOD(test::GpuFixture, "the residual stop works in the step: both projections report, the field stays divergence-free",
                 "[grid]") {
    GridConfig cfg = open_box(32, 32, Solver::Multigrid, 1e-4f);
    cfg.pressure_iterations = 12;
    cfg.emitters = {test::push_force({0.3f, 0.5f})};
    grid::GridFluid fluid(*ctx, cfg, 0.02f, {});
    run([&](gpu::Recorder& rec) {
        for (int s = 0; s < 3; ++s) fluid.record_step(rec, 0.02 * s, s);
    });
    for (int projection : {0, 1}) {
        const grid::GridFluid::PressureStop stop = fluid.pressure_stop(projection);
        INFO("projection " << projection << ": " << stop.used << " cycles, ratio " << stop.last_ratio);
        CHECK(stop.converged);
        CHECK(stop.used >= 1);
        CHECK(stop.used < cfg.pressure_iterations);
        CHECK(stop.last_ratio <= 1e-4f);
    }
}

// The frame statistics (pressure_solves, pressure_iterations, pressure_converged) copy the
// stop's record on the GPU after every step; here against the same grid stepped on its own, one
// step per submission, with the blocking pressure_stop() read after each.
TEST_CASE_METHOD(test::GpuFixture, "frame statistics count the iterations each pressure solve used before its stop",
                 "[grid][stats]") {
    for (const float tolerance : {1e-4f, 1e-12f, 0.0f}) {
        INFO("tolerance " << tolerance);
        GridConfig domain = open_box(32, 32, Solver::Multigrid, tolerance);
        domain.pressure_iterations = 12;   // V-cycles
        const SceneConfig scene = test::smoke_scene("stop-stats", domain, {0.3f, 0.5f});
        const GridConfig& cfg = *scene.grid;
        const auto sim = test::start_with_stats(scene);
        grid::GridFluid alone(*ctx, cfg, scene.time.dt, scene.render);
        int converged_somewhere = 0;
        for (int f = 0; f < 6; ++f) {
            INFO("frame " << f);
            REQUIRE(sim->advance(false));
            run([&](gpu::Recorder& rec) { alone.record_step(rec, scene.time.dt * f, f); });
            int used = 0, converged = 0;
            for (int projection : {0, 1}) {
                const grid::GridFluid::PressureStop stop = alone.pressure_stop(projection);
                used += tolerance > 0 ? stop.used : cfg.pressure_iterations;
                converged += stop.converged ? 1 : 0;
            }
            (void)sim->snapshot();   // finishes the frame: its statistics are harvested
            const std::optional<FrameStats> s = test::last_frame_stats(*sim);
            REQUIRE(s);
            CHECK(s->frame == f);
            CHECK(s->pressure_solves == 2);
            UNSCOPED_INFO("used " << used << ", converged " << converged);
            CHECK(s->pressure_iterations == used);
            CHECK(s->pressure_converged == converged);
            converged_somewhere += converged;
        }
        // The three cases are what they claim: a reachable tolerance stops solves short of the
        // cap, one out of reach and none never do.
        if (tolerance == 1e-4f) CHECK(converged_somewhere > 0);
        else CHECK(converged_somewhere == 0);
        test::check_validation(*sim);
    }
}
