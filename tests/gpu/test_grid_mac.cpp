// The staggered (MAC) layout's kernels against the double reference (reference/grid_mac.hpp),
// face by face, on a small grid with a box and a circle so that every face rule is exercised;
// and the property the layout is for: its projection leaves the compact divergence at the
// float floor.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>

#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"

using namespace slosh;
using reference::Plane;
using test::max_diff;
using test::plane_of;
using test::random_plane;
using test::to_float;

namespace {

// tests/gpu/test_grid_kernels.cpp's grid (24x20, a box and a circle) with the MAC layout.
GridConfig mac_config(Solver solver) {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);
    g.layout = GridLayout::Mac;
    g.width = 24;
    g.height = 20;
    g.solver = solver;
    g.viscosity = 2e-3f;
    g.diffusion_iterations = 9;
    g.pressure_iterations = 13;
    g.layers = {{"a", {1, 0, 0}, 1e-3f}, {"b", {0, 0, 1}, 0.0f}};
    g.obstacles = test::box_and_circle();
    Emitter e;
    e.position = {0.2f, 0.2f};
    e.radius = 0.05f;
    e.force = {1.0f, 0.0f};
    g.emitters = {e};
    return g;
}

struct Setup {
    GridConfig cfg;
    reference::Grid<double> g;
    float dt = 0.05f;
    explicit Setup(Solver s) : cfg(mac_config(s)), g(cfg) {}
    void regrid() { g = reference::Grid<double>(cfg); }
    // Random faces in [lo, hi), the solid ones 0, rounded to float (what the GPU sees).
    std::pair<Plane<double>, Plane<double>> faces(std::mt19937& rng, double lo, double hi) const {
        std::uniform_real_distribution<double> d(lo, hi);
        const auto n = std::size_t(g.cells());
        Plane<double> u(n), v(n);
        for (std::size_t c = 0; c < n; ++c) {
            u[c] = double(float(d(rng)));
            v[c] = double(float(d(rng)));
        }
        reference::mac_zero_solid_faces(g, u, v);
        return {u, v};
    }
};

Plane<double> rounded(const Plane<double>& p) {
    Plane<double> r(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) r[k] = double(float(p[k]));
    return r;
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "mac divergence, pressure and gradient match the reference", "[kernels][grid][mac]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    Setup s(solver);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(5);
    const auto [u0, v0] = s.faces(rng, -1, 1);
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0); });

    Plane<double> div, p, u = u0, v = v0;
    reference::mac_divergence(s.g, u0, v0, div);
    reference::pressure_solve(s.g, div, p, s.cfg.pressure_iterations, solver);
    reference::mac_subtract_gradient(s.g, u, v, p);
    const std::vector<float> gdiv = fluid.download(grid::FieldId::Divergence);
    const std::vector<float> gp = fluid.download(grid::FieldId::Pressure);
    const std::vector<float> gvel = fluid.download(grid::FieldId::Velocity);
    REQUIRE(test::fluid_max_abs(s.g, div) > 10);   // |div| ~ 2/h = 40
    CHECK(max_diff(gdiv, 0, div) < 1e-4);
    CHECK(max_diff(gp, 0, p) < 1e-5);
    CHECK(max_diff(gvel, 0, u) < 1e-4);
    CHECK(max_diff(gvel, 1, v) < 1e-4);
    // Every solid face still holds 0.
    Plane<double> gu = plane_of(gvel, 0, s.g.cells()), gv = plane_of(gvel, 1, s.g.cells()), zu = gu, zv = gv;
    reference::mac_zero_solid_faces(s.g, zu, zv);
    CHECK(gu == zu);
    CHECK(gv == zv);
}

TEST_CASE_METHOD(test::GpuFixture, "mac projection leaves the discrete divergence at the float floor, with walls and obstacles",
                 "[kernels][grid][mac]") {
    // Multigrid to convergence (the residual falls ~10x a cycle; 12 cycles reach float
    // rounding): the compact divergence of the projected faces is the solve's residual,
    // so it falls with it. Stam's collocated projection, the same solve, leaves its own (2h)
    // divergence far above: the compact Laplacian is not the product of its divergence and
    // gradient (docs/accuracy.md "The collocated floor").
    const GridLayout layout = GENERATE(GridLayout::Mac, GridLayout::Collocated);
    Setup s(Solver::Multigrid);
    s.cfg.layout = layout;
    s.cfg.pressure_iterations = 12;
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(17);
    auto [u0, v0] = s.faces(rng, -1, 1);
    if (layout == GridLayout::Collocated) {
        u0 = rounded(random_plane(s.g, rng, -1, 1));
        v0 = rounded(random_plane(s.g, rng, -1, 1));
    }
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0); });
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const Plane<double> u = plane_of(vel, 0, s.g.cells()), v = plane_of(vel, 1, s.g.cells());
    Plane<double> before, after;
    if (layout == GridLayout::Mac) {
        reference::mac_divergence(s.g, u0, v0, before);
        reference::mac_divergence(s.g, u, v, after);
    } else {
        reference::divergence(s.g, u0, v0, before);
        reference::divergence(s.g, u, v, after);
    }
    const double ratio = test::fluid_max_abs(s.g, after) / test::fluid_max_abs(s.g, before);
    INFO("layout " << (layout == GridLayout::Mac ? "mac" : "collocated") << ": max |div| after / before = " << ratio);
    if (layout == GridLayout::Mac) {
        // Float rounding of face differences of O(1) values over h: a few 1e-7 of the input's.
        CHECK(ratio < 2e-6);
    } else {
        CHECK(ratio > 1e-2);
    }
}

TEST_CASE_METHOD(test::GpuFixture, "mac diffuse matches the reference on the face grids", "[kernels][grid][mac]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    Setup s(solver);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(7);
    const auto [u0, v0] = s.faces(rng, -1, 1);
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    run([&](gpu::Recorder& rec) { fluid.record_diffuse(rec, grid::FieldId::Velocity, s.cfg.diffusion_iterations); });
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const double a = double(s.cfg.viscosity) * s.dt / (s.g.h * s.g.h);
    Plane<double> u, v;
    reference::mac_diffuse(s.g, 0, u, u0, a, s.cfg.diffusion_iterations, solver);
    reference::mac_diffuse(s.g, 1, v, v0, a, s.cfg.diffusion_iterations, solver);
    double changed = 0;
    for (std::size_t c = 0; c < u.size(); ++c) changed = std::max(changed, std::abs(u[c] - u0[c]));
    REQUIRE(changed > 0.05);   // the stencil did act
    CHECK(max_diff(vel, 0, u) < 1e-5);
    CHECK(max_diff(vel, 1, v) < 1e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "mac advection of the faces and of the dye matches the reference, through walls and obstacles",
                 "[kernels][grid][mac][advection]") {
    const Advection scheme = GENERATE(Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc);
    const Backtrace trace = GENERATE(Backtrace::Euler, Backtrace::Rk2);
    const Interpolation interp = GENERATE(Interpolation::Linear, Interpolation::MonotoneCubic);
    INFO("scheme " << int(scheme) << ", back-trace " << int(trace) << ", interpolation " << int(interp));
    Setup s(Solver::Jacobi);
    s.cfg.width = 23;   // odd sizes
    s.cfg.height = 19;
    s.cfg.advection = scheme;
    s.cfg.backtrace = trace;
    s.cfg.interpolation = interp;
    s.cfg.layers[1].conserve = true;
    s.regrid();
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(13);
    // Traces of up to 2.5 cells: many reach walls and obstacles (clamps, dropped taps, the
    // schemes' fallbacks), many stay clear (the full schemes).
    const double vmax = 2.5 * s.g.h / s.dt;
    const auto [u0, v0] = s.faces(rng, -vmax, vmax);
    std::vector<Plane<double>> dye0;
    for (int l = 0; l < 2; ++l) dye0.push_back(rounded(random_plane(s.g, rng, 0.0, 1.0)));
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    fluid.upload(grid::FieldId::Dye, to_float({&dye0[0], &dye0[1]}));
    run([&](gpu::Recorder& rec) {
        fluid.record_advect(rec, grid::FieldId::Dye);
        fluid.record_advect(rec, grid::FieldId::Velocity);
    });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const reference::AdvectScheme as{scheme, interp, trace};
    for (int l = 0; l < 2; ++l) {
        Plane<double> ref;
        reference::mac_advect_scalar(s.g, ref, dye0[std::size_t(l)], u0, v0, double(s.dt), as);
        if (l == 1) reference::conserve_total(s.g, ref, reference::fluid_sum(s.g, dye0[1]));
        CHECK(max_diff(dye, l, ref) < 1e-5);
    }
    Plane<double> u = u0, v = v0;
    reference::mac_advect_velocity(s.g, u, v, double(s.dt), as);
    double moved = 0;
    for (std::size_t c = 0; c < u.size(); ++c) moved = std::max(moved, std::abs(u[c] - u0[c]));
    REQUIRE(moved > 0.1 * vmax);
    CHECK(max_diff(vel, 0, u) < 1e-5 * vmax);
    CHECK(max_diff(vel, 1, v) < 1e-5 * vmax);
    if (interp == Interpolation::MonotoneCubic) {
        // The cubic is really taken (not the bilinear fallback everywhere): it moves the faces
        // and the dye away from the bilinear answer by far more than the tolerance above.
        Plane<double> ul = u0, vl = v0, dl;
        reference::mac_advect_velocity(s.g, ul, vl, double(s.dt), {scheme, Interpolation::Linear, trace});
        reference::mac_advect_scalar(s.g, dl, dye0[0], u0, v0, double(s.dt), {scheme, Interpolation::Linear, trace});
        CHECK(max_diff(vel, 0, ul) > 1e-2 * vmax);
        CHECK(max_diff(vel, 1, vl) > 1e-2 * vmax);
        CHECK(max_diff(dye, 0, dl) > 1e-2);
    }
}

TEST_CASE_METHOD(test::GpuFixture, "mac sources add velocity to the faces and dye to the cells as the reference",
                 "[kernels][grid][mac]") {
    Setup s(Solver::Jacobi);
    Splat splat;
    splat.position = {0.6f, 0.25f};
    splat.radius = 0.07f;
    splat.layer = 1;
    splat.amount = 3.0f;
    splat.velocity = {-0.5f, 2.0f};
    s.cfg.splats = {splat};
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 2.0f;
    s.cfg.emitters[0].position = {0.05f, 0.3f};   // near the wall: the face box's edge
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    run([&](gpu::Recorder& rec) { fluid.record_sources(rec, 0.0, 0); });
    const Emitter& e = s.cfg.emitters[0];
    const auto n = std::size_t(s.g.cells());
    const double dt = s.dt;
    Plane<double> dye0(n, 0.0), dye1(n, 0.0), u(n, 0.0), v(n, 0.0);
    reference::add_source(s.g, dye0, glm::dvec2(e.position), double(e.radius), double(e.rate) * dt);
    reference::add_source(s.g, dye1, glm::dvec2(splat.position), double(splat.radius), double(splat.amount));
    reference::mac_add_velocity_source(s.g, u, v, glm::dvec2(e.position), double(e.radius),
                                       glm::dvec2(e.force) * dt);
    reference::mac_add_velocity_source(s.g, u, v, glm::dvec2(splat.position), double(splat.radius),
                                       glm::dvec2(splat.velocity));
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    REQUIRE(reference::mac_face_norm(s.g, u, v) > 1.0);
    CHECK(max_diff(dye, 0, dye0) < 1e-6);
    CHECK(max_diff(dye, 1, dye1) < 1e-5);
    CHECK(max_diff(vel, 0, u) < 1e-5);
    CHECK(max_diff(vel, 1, v) < 1e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "mac velocity steps match the reference mac_vel_step", "[kernels][grid][mac]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    const Advection scheme = GENERATE(Advection::SemiLagrangian, Advection::MacCormack);
    Setup s(solver);
    s.cfg.advection = scheme;
    s.cfg.pressure_warm_start = true;
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(23);
    auto [u, v] = s.faces(rng, -1, 1);
    fluid.upload(grid::FieldId::Velocity, to_float({&u, &v}));
    const int steps = 4;
    run([&](gpu::Recorder& rec) {
        for (int k = 0; k < steps; ++k) fluid.record_velocity_step(rec, k);
    });
    Plane<double> p0(u.size(), 0.0), p1(u.size(), 0.0);
    for (int k = 0; k < steps; ++k)
        reference::mac_vel_step(s.g, u, v, double(s.cfg.viscosity), double(s.dt), s.cfg.diffusion_iterations,
                                s.cfg.pressure_iterations, solver, &p0, &p1, {scheme, Interpolation::Linear, Backtrace::Euler});
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    REQUIRE(reference::mac_face_norm(s.g, u, v) > 0.5);
    CHECK(max_diff(vel, 0, u) < 1e-4);
    CHECK(max_diff(vel, 1, v) < 1e-4);
}

TEST_CASE_METHOD(test::GpuFixture, "mac whole scene steps match the reference GridSolver: dye layers, emitters, splats, obstacles, every scheme",
                 "[kernels][grid][mac]") {
    // tests/gpu/test_grid_kernels.cpp's whole-step comparisons on the staggered layout: face
    // viscosity, a diffusing layer and a conserved one, an emitter of dye and force from step 0,
    // a splat of dye and velocity landing on step 4, the box and the circle; 10 steps.
    struct Case {
        Solver solver;
        bool warm;                           // grid.pressure_warm_start
        Advection dye;
        std::optional<Advection> velocity;   // grid.velocity_advection
        Interpolation interp;
        Backtrace trace;
        int rounds = 1;                      // grid.pressure_refinements
        int width = 24, height = 20;         // multigrid: above its tail's 1024 cells, so level 0 runs the full-grid passes
    };
    const Case c = GENERATE(Case{Solver::Jacobi, false, Advection::SemiLagrangian, {}, Interpolation::Linear, Backtrace::Euler},
                            Case{Solver::RedBlackGaussSeidel, true, Advection::SemiLagrangian, {}, Interpolation::MonotoneCubic,
                                 Backtrace::Euler},
                            Case{Solver::RedBlackGaussSeidel, false, Advection::MacCormack, {}, Interpolation::MonotoneCubic,
                                 Backtrace::Rk2},
                            Case{Solver::Jacobi, true, Advection::Bfecc, Advection::SemiLagrangian, Interpolation::Linear,
                                 Backtrace::Rk2},
                            Case{Solver::RedBlackGaussSeidel, false, Advection::Bfecc, {}, Interpolation::MonotoneCubic,
                                 Backtrace::Euler},
                            Case{Solver::Multigrid, false, Advection::SemiLagrangian, {}, Interpolation::Linear,
                                 Backtrace::Euler, 1, 40, 36},
                            Case{Solver::Multigrid, true, Advection::MacCormack, {}, Interpolation::MonotoneCubic,
                                 Backtrace::Rk2, 2, 40, 36});
    INFO("solver " << int(c.solver) << ", warm " << c.warm << ", dye " << int(c.dye) << ", velocity "
                   << int(c.velocity.value_or(c.dye)) << ", interpolation " << int(c.interp) << ", back-trace " << int(c.trace)
                   << ", rounds " << c.rounds);
    Setup s(c.solver);
    s.cfg.pressure_refinements = c.rounds;
    s.cfg.width = c.width;
    s.cfg.height = c.height;
    s.regrid();
    s.cfg.pressure_warm_start = c.warm;
    s.cfg.advection = c.dye;
    s.cfg.velocity_advection = c.velocity;
    s.cfg.interpolation = c.interp;
    s.cfg.backtrace = c.trace;
    s.cfg.layers[1].conserve = true;
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 4.0f;
    s.cfg.emitters[0].force = {6.0f, 2.0f};
    s.cfg.splats = {test::step_splat(0.2f, 1)};   // step 4 (t = 0.2 = 4 dt exactly in double and float*double)
    const auto [ref, dye, vel] = test::step_with_reference(*this, s.cfg, s.dt, 10);
    const double peak = std::max(test::fluid_max_abs(s.g, ref.u), test::fluid_max_abs(s.g, ref.v));
    REQUIRE(peak > 0.1);   // the flow is real
    REQUIRE(test::fluid_max_abs(s.g, ref.dye[1]) > 0.1);   // the splat landed
    // 10 steps of float arithmetic through every pass: 1e-5 of the field's scale (measured: at
    // most 4e-7 on the faces, 1.1e-6 on the dye).
    CHECK(max_diff(vel, 0, ref.u) < 1e-5 * std::max(1.0, peak));
    CHECK(max_diff(vel, 1, ref.v) < 1e-5 * std::max(1.0, peak));
    for (int l = 0; l < 2; ++l) CHECK(max_diff(dye, l, ref.dye[std::size_t(l)]) < 1e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "mac whole steps are deterministic and keep every solid face at 0", "[kernels][grid][mac]") {
    Setup s(Solver::RedBlackGaussSeidel);
    s.cfg.advection = Advection::Bfecc;
    s.cfg.backtrace = Backtrace::Rk2;
    s.cfg.layers[1].conserve = true;
    s.cfg.emitters[0].layer = 1;
    s.cfg.emitters[0].rate = 3.0f;
    s.cfg.emitters[0].force = {6.0f, 2.0f};
    auto run_once = [&]() {
        grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
        run([&](gpu::Recorder& rec) {
            for (int k = 0; k < 6; ++k) fluid.record_step(rec, k * double(s.dt), k);
        });
        return std::pair{fluid.download(grid::FieldId::Velocity), fluid.download(grid::FieldId::Dye)};
    };
    const auto a = run_once(), b = run_once();
    CHECK(a.first == b.first);
    CHECK(a.second == b.second);
    Plane<double> u = plane_of(a.first, 0, s.g.cells()), v = plane_of(a.first, 1, s.g.cells()), zu = u, zv = v;
    REQUIRE(reference::mac_face_norm(s.g, u, v) > 0.1);
    reference::mac_zero_solid_faces(s.g, zu, zv);
    CHECK(u == zu);
    CHECK(v == zv);
}
