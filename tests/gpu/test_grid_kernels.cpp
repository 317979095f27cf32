// Every grid kernel against the double-precision CPU reference (engine/reference), cell by
// cell, on small grids with obstacles so that every boundary rule is exercised.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>

#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"
#include "reference/grid_reference.hpp"

using namespace slosh;
using reference::Plane;
using test::max_diff;
using test::plane_of;
using test::random_plane;
using test::to_float;

namespace {

// A 24x20 grid, cell 1/20 m, with a box and a circle in it; one emitter with a force so
// the velocity field exists; two dye layers with different rates.
GridConfig small_config(Solver solver) {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);   // Stam's kernels; a test sets other knobs itself
    g.width = 24;
    g.height = 20;
    g.solver = solver;
    g.viscosity = 2e-3f;
    g.diffusion_iterations = 9;
    g.pressure_iterations = 13;
    g.layers = {{"a", {1, 0, 0}, 1e-3f}, {"b", {0, 0, 1}, 0.0f}, {"c", {0, 1, 0}, 4e-3f}};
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
    explicit Setup(Solver s) : cfg(small_config(s)), g(cfg) {}
};

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "diffuse matches the reference for scalar and velocity planes", "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    Setup s(solver);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(7);
    const double h = s.g.h;

    // Dye: three layers, one of them not diffusing.
    std::vector<Plane<double>> dye0;
    for (int l = 0; l < 3; ++l) dye0.push_back(random_plane(s.g, rng, 0.0, 2.0));
    fluid.upload(grid::FieldId::Dye, to_float({&dye0[0], &dye0[1], &dye0[2]}));
    // Velocity: u and v with their own ghost rules.
    const Plane<double> u0 = random_plane(s.g, rng, -1, 1), v0 = random_plane(s.g, rng, -1, 1);
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));

    const double a_visc = double(s.cfg.viscosity) * s.dt / (h * h);
    run([&](gpu::Recorder& rec) {
        // Each dye layer at its own rate (one of them 0: left as it is), the velocity at the
        // scene's viscosity.
        fluid.record_diffuse(rec, grid::FieldId::Dye, s.cfg.diffusion_iterations);
        fluid.record_diffuse(rec, grid::FieldId::Velocity, s.cfg.diffusion_iterations);
    });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);

    for (int l = 0; l < 3; ++l) {
        const double a = double(s.cfg.layers[std::size_t(l)].diffusion) * s.dt / (h * h);
        Plane<double> ref(dye0[0].size());
        reference::diffuse(s.g, reference::PlaneKind::Scalar, ref, dye0[std::size_t(l)], a, s.cfg.diffusion_iterations, solver);
        // Float against double over 9 iterations of an averaging stencil: 1e-5 of the range.
        CHECK(max_diff(dye, l, ref) < 2e-5);
    }
    Plane<double> u(u0.size()), v(v0.size());
    reference::diffuse(s.g, reference::PlaneKind::U, u, u0, a_visc, s.cfg.diffusion_iterations, solver);
    reference::diffuse(s.g, reference::PlaneKind::V, v, v0, a_visc, s.cfg.diffusion_iterations, solver);
    CHECK(max_diff(vel, 0, u) < 1e-5);
    CHECK(max_diff(vel, 1, v) < 1e-5);
}

// docs/kernels.md "Diffusion: the sweeps a solve needs": on the default scene's grid (128 x 64,
// its obstacles, its air and steam) the rule takes 2 sweeps where Stam's code takes 20, and the
// two results agree to float rounding.
TEST_CASE_METHOD(test::GpuFixture, "the diffusion rule's 2 sweeps match 20 to float rounding on the default scene's grid", "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    const SceneConfig scene = default_scene();
    GridConfig cfg = *scene.grid;
    cfg.solver = solver;
    cfg.obstacles.insert(cfg.obstacles.end(), scene.obstacles.begin(), scene.obstacles.end());
    const float dt = scene.time.dt;
    REQUIRE(cfg.diffusion_sweeps(cfg.viscosity, dt) == 2);
    REQUIRE(cfg.dye_diffusion_sweeps(dt) == 2);
    const reference::Grid<double> g(cfg);
    std::mt19937 rng(31);
    const Plane<double> u0 = random_plane(g, rng, -1, 1), v0 = random_plane(g, rng, -1, 1);
    const Plane<double> d0 = random_plane(g, rng, 0, 1);
    auto solve = [&](int sweeps) {
        grid::GridFluid fluid(*ctx, cfg, dt, {});
        fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
        fluid.upload(grid::FieldId::Dye, to_float({&d0}));
        run([&](gpu::Recorder& rec) {
            fluid.record_diffuse(rec, grid::FieldId::Velocity, sweeps);
            fluid.record_diffuse(rec, grid::FieldId::Dye, sweeps);
        });
        std::vector<float> out = fluid.download(grid::FieldId::Velocity);
        const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
        out.insert(out.end(), dye.begin(), dye.end());
        return out;
    };
    const std::vector<float> two = solve(2), twenty = solve(20);
    REQUIRE(two.size() == twenty.size());
    double worst = 0, change = 0;
    const std::vector<float> start = [&] {
        std::vector<float> s = to_float({&u0, &v0});
        const std::vector<float> d = to_float({&d0});
        s.insert(s.end(), d.begin(), d.end());
        return s;
    }();
    for (std::size_t k = 0; k < two.size(); ++k) {
        worst = std::max(worst, double(std::abs(two[k] - twenty[k])));
        change = std::max(change, double(std::abs(two[k] - start[k])));
    }
    INFO("max |2 sweeps - 20 sweeps| = " << worst << ", max change by the solve " << change << " (fields of magnitude <= 1)");
    // The bound: 8a rho^2 <= 2^-24 = 6e-8 of max |x0| = 1, plus float rounding of ~1e-7
    // (values up to 1). 3e-7 is 5 ulps at 1.
    CHECK(worst <= 3e-7);
    CHECK(change > 1e-3);   // and the solve does diffuse
}

TEST_CASE_METHOD(test::GpuFixture, "advect matches the reference, through walls and obstacles", "[kernels][grid]") {
    Setup s(Solver::Jacobi);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(11);
    // Velocities up to 4 m/s with dt 0.05 and h 0.05: traces of up to 4 cells, so many
    // land on walls and obstacles and get clamped or renormalised.
    const Plane<double> u0 = random_plane(s.g, rng, -4, 4), v0 = random_plane(s.g, rng, -4, 4);
    std::vector<Plane<double>> dye0;
    for (int l = 0; l < 3; ++l) dye0.push_back(random_plane(s.g, rng, 0.0, 1.0));
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    fluid.upload(grid::FieldId::Dye, to_float({&dye0[0], &dye0[1], &dye0[2]}));
    run([&](gpu::Recorder& rec) {
        fluid.record_advect(rec, grid::FieldId::Dye);      // dye by the velocity
        fluid.record_advect(rec, grid::FieldId::Velocity); // then self-advection
    });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    for (int l = 0; l < 3; ++l) {
        Plane<double> ref(u0.size());
        reference::advect(s.g, ref, dye0[std::size_t(l)], u0, v0, double(s.dt));
        CHECK(max_diff(dye, l, ref) < 1e-5);   // bilinear weights in float: ~1e-6 of the range
    }
    Plane<double> u(u0.size()), v(v0.size());
    reference::advect(s.g, u, u0, u0, v0, double(s.dt));
    reference::advect(s.g, v, v0, u0, v0, double(s.dt));
    CHECK(max_diff(vel, 0, u) < 4e-5);
    CHECK(max_diff(vel, 1, v) < 4e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "divergence, pressure and gradient match the reference", "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    Setup s(solver);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(5);
    const Plane<double> u0 = random_plane(s.g, rng, -1, 1), v0 = random_plane(s.g, rng, -1, 1);
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0); });

    Plane<double> div(u0.size()), p(u0.size()), u = u0, v = v0;
    reference::divergence(s.g, u0, v0, div);
    reference::pressure_solve(s.g, div, p, s.cfg.pressure_iterations, solver);
    reference::subtract_gradient(s.g, u, v, p);

    const std::vector<float> gdiv = fluid.download(grid::FieldId::Divergence);
    const std::vector<float> gp = fluid.download(grid::FieldId::Pressure);
    const std::vector<float> gvel = fluid.download(grid::FieldId::Velocity);
    // |div| ~ 1/h = 20: float rounding of the two differences is ~2e-6 of that.
    CHECK(max_diff(gdiv, 0, div) < 1e-4);
    CHECK(max_diff(gp, 0, p) < 1e-5);      // |p| ~ h^2 |div| ~ 0.05
    CHECK(max_diff(gvel, 0, u) < 1e-4);
    CHECK(max_diff(gvel, 1, v) < 1e-4);
}

TEST_CASE_METHOD(test::GpuFixture, "sources match the reference add_source", "[kernels][grid]") {
    Setup s(Solver::Jacobi);
    Splat splat;
    splat.position = {0.6f, 0.25f};
    splat.radius = 0.07f;
    splat.layer = 2;
    splat.amount = 3.0f;
    splat.velocity = {-0.5f, 2.0f};
    s.cfg.splats = {splat};
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 2.0f;
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    run([&](gpu::Recorder& rec) { fluid.record_sources(rec, 0.0, 0); });

    const Emitter& e = s.cfg.emitters[0];
    const auto n = std::size_t(s.g.cells());
    Plane<double> dye0(n, 0.0), dye2(n, 0.0), u(n, 0.0), v(n, 0.0);
    const double dt = s.dt;
    reference::add_source(s.g, dye0, glm::dvec2(e.position), double(e.radius), double(e.rate) * dt);
    reference::add_source(s.g, u, glm::dvec2(e.position), double(e.radius), double(e.force.x) * dt);
    reference::add_source(s.g, dye2, glm::dvec2(splat.position), double(splat.radius), double(splat.amount));
    reference::add_source(s.g, u, glm::dvec2(splat.position), double(splat.radius), double(splat.velocity.x));
    reference::add_source(s.g, v, glm::dvec2(splat.position), double(splat.radius), double(splat.velocity.y));

    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    CHECK(reference::fluid_sum(s.g, dye2) > 1.0);   // the splat did land on fluid cells
    CHECK(max_diff(dye, 0, dye0) < 1e-6);
    CHECK(max_diff(dye, 1, Plane<double>(n, 0.0)) == 0.0);
    CHECK(max_diff(dye, 2, dye2) < 1e-5);
    CHECK(max_diff(vel, 0, u) < 1e-5);
    CHECK(max_diff(vel, 1, v) < 1e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "whole steps match the reference GridSolver", "[kernels][grid]") {
    const Solver solver = GENERATE(Solver::Jacobi, Solver::RedBlackGaussSeidel);
    const bool warm = GENERATE(false, true);   // Stam's p0 = 0, or the previous step's pressure
    Setup s(solver);
    s.cfg.pressure_warm_start = warm;
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 4.0f;
    s.cfg.emitters[0].force = {6.0f, 2.0f};
    // Lands on step 4 (t = 0.2 = 4 dt exactly in double and float*double).
    s.cfg.splats = {test::step_splat(0.2f, 2)};
    s.dt = 0.05f;

    const auto [ref, dye, vel] = test::step_with_reference(*this, s.cfg, s.dt, 12);
    double peak_u = 0;
    for (double x : ref.u) peak_u = std::max(peak_u, std::abs(x));
    REQUIRE(peak_u > 0.1);   // the flow is real, not a trivially zero comparison
    // 12 steps of float arithmetic through every pass: 1e-4 of the field's scale.
    CHECK(max_diff(vel, 0, ref.u) < 1e-4 * std::max(1.0, peak_u));
    CHECK(max_diff(vel, 1, ref.v) < 1e-4 * std::max(1.0, peak_u));
    for (int l = 0; l < 3; ++l) CHECK(max_diff(dye, l, ref.dye[std::size_t(l)]) < 2e-4);
}

TEST_CASE_METHOD(test::GpuFixture, "solid cells stay exactly zero on the GPU", "[kernels][grid]") {
    // Every scheme: the sharper ones hold ghosts in the solid cells while their stages run
    // (ghost_fill.comp) and must leave none behind in any buffer a field reads next.
    const Advection scheme = GENERATE(Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc);
    const Interpolation interp = GENERATE(Interpolation::Linear, Interpolation::MonotoneCubic);
    const VelocityStep split = GENERATE(VelocityStep::Stam, VelocityStep::Reflection);
    const GridLayout layout = GENERATE(GridLayout::Collocated, GridLayout::Mac);   // MAC: its faces inside the solids
    INFO("scheme " << int(scheme) << ", interpolation " << int(interp) << ", velocity step " << int(split) << ", layout "
                   << int(layout));
    Setup s(Solver::Jacobi);
    s.cfg.advection = scheme;
    s.cfg.interpolation = interp;
    s.cfg.velocity_step = split;
    s.cfg.layout = layout;
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 4.0f;
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    run([&](gpu::Recorder& rec) {
        for (int k = 0; k < 6; ++k) fluid.record_step(rec, double(k) * double(s.dt), k);
    });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const auto n = std::size_t(s.g.cells());
    int nonzero = 0;
    for (std::size_t c = 0; c < n; ++c)
        if (s.g.solid[c]) {
            for (int p = 0; p < 3; ++p) nonzero += dye[std::size_t(p) * n + c] != 0.0f;
            if (layout == GridLayout::Collocated)
                for (int p = 0; p < 2; ++p) nonzero += vel[std::size_t(p) * n + c] != 0.0f;
        }
    if (layout == GridLayout::Mac)   // every solid face (either of its cells solid) holds 0
        for (int j = 0; j < s.g.H + 2; ++j)
            for (int i = 0; i < s.g.W + 2; ++i)
                for (int p = 0; p < 2; ++p)
                    if (reference::mac_face_solid(s.g, p, i, j)) nonzero += vel[std::size_t(p) * n + std::size_t(s.g.idx(i, j))] != 0.0f;
    CHECK(nonzero == 0);
}

TEST_CASE_METHOD(test::GpuFixture, "MacCormack, BFECC, the monotone cubic and the RK2 back-trace match the reference, through walls and obstacles",
                 "[kernels][grid][advection]") {
    const Advection scheme = GENERATE(Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc);
    const Interpolation interp = GENERATE(Interpolation::Linear, Interpolation::MonotoneCubic);
    const Backtrace trace = GENERATE(Backtrace::Euler, Backtrace::Rk2);
    // Stam's: the test above.
    if (scheme == Advection::SemiLagrangian && interp == Interpolation::Linear && trace == Backtrace::Euler) return;
    INFO("scheme " << int(scheme) << ", interpolation " << int(interp) << ", back-trace " << int(trace));
    // An odd-sized grid (23x19) with the box and the circle; layer "b" keeps its total.
    Setup s(Solver::Jacobi);
    s.cfg.width = 23;
    s.cfg.height = 19;
    s.cfg.advection = scheme;
    s.cfg.interpolation = interp;
    s.cfg.backtrace = trace;
    s.cfg.layers[1].conserve = true;
    s.g = reference::Grid<double>(s.cfg);
    grid::GridFluid fluid(*ctx, s.cfg, s.dt, {});
    std::mt19937 rng(13);
    // Traces of up to 2.5 cells: many land beside walls and obstacles (the fallbacks) and many
    // away from them (the full schemes); rough fields so that the limiter and the slope caps act.
    const double vmax = 2.5 * s.g.h / s.dt;
    const Plane<double> u0 = random_plane(s.g, rng, -vmax, vmax), v0 = random_plane(s.g, rng, -vmax, vmax);
    std::vector<Plane<double>> dye0;
    for (int l = 0; l < 3; ++l) dye0.push_back(random_plane(s.g, rng, 0.0, 1.0));
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    fluid.upload(grid::FieldId::Dye, to_float({&dye0[0], &dye0[1], &dye0[2]}));
    run([&](gpu::Recorder& rec) {
        fluid.record_advect(rec, grid::FieldId::Dye);
        fluid.record_advect(rec, grid::FieldId::Velocity);
    });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    // The reference from the float inputs the GPU saw, so that only the arithmetic differs.
    auto rounded = [](const Plane<double>& p) {
        Plane<double> r(p.size());
        for (std::size_t k = 0; k < p.size(); ++k) r[k] = double(float(p[k]));
        return r;
    };
    const Plane<double> u0f = rounded(u0), v0f = rounded(v0);
    const reference::AdvectScheme as{scheme, interp, trace};
    for (int l = 0; l < 3; ++l) {
        const Plane<double> src = rounded(dye0[std::size_t(l)]);
        Plane<double> ref;
        reference::advect(s.g, ref, src, u0f, v0f, double(s.dt), as);
        if (l == 1) {
            reference::conserve_total(s.g, ref, reference::fluid_sum(s.g, src));
            CHECK(std::abs(reference::fluid_sum(s.g, plane_of(dye, 1, s.g.cells())) / reference::fluid_sum(s.g, src) - 1) < 1e-5);
        }
        // Float against double through two to three interpolations: 1e-5 of the [0, 1) range.
        CHECK(max_diff(dye, l, ref) < 1e-5);
    }
    Plane<double> u, v;
    reference::advect(s.g, u, u0f, u0f, v0f, double(s.dt), as, reference::PlaneKind::U);
    reference::advect(s.g, v, v0f, u0f, v0f, double(s.dt), as, reference::PlaneKind::V);
    CHECK(max_diff(vel, 0, u) < 1e-5 * vmax);
    CHECK(max_diff(vel, 1, v) < 1e-5 * vmax);
}

TEST_CASE_METHOD(test::GpuFixture, "whole steps with MacCormack or BFECC and a conserved layer match the reference GridSolver",
                 "[kernels][grid][advection]") {
    struct Case {
        Advection dye;
        std::optional<Advection> velocity;   // grid.velocity_advection
        Interpolation interp;
        Backtrace trace;
    };
    const Case c = GENERATE(Case{Advection::MacCormack, {}, Interpolation::Linear, Backtrace::Euler},
                            Case{Advection::MacCormack, {}, Interpolation::MonotoneCubic, Backtrace::Euler},
                            Case{Advection::Bfecc, {}, Interpolation::Linear, Backtrace::Euler},
                            Case{Advection::Bfecc, {}, Interpolation::MonotoneCubic, Backtrace::Euler},
                            // per-field schemes: sharp dye on Stam's velocity, and the reverse
                            Case{Advection::Bfecc, Advection::SemiLagrangian, Interpolation::Linear, Backtrace::Rk2},
                            Case{Advection::SemiLagrangian, Advection::MacCormack, Interpolation::Linear, Backtrace::Euler});
    INFO("dye " << int(c.dye) << ", velocity " << int(c.velocity.value_or(c.dye)) << ", interpolation " << int(c.interp)
                << ", back-trace " << int(c.trace));
    Setup s(Solver::RedBlackGaussSeidel);
    s.cfg.advection = c.dye;
    s.cfg.velocity_advection = c.velocity;
    s.cfg.interpolation = c.interp;
    s.cfg.backtrace = c.trace;
    s.cfg.layers[2].conserve = true;
    s.cfg.emitters[0].layer = 0;
    s.cfg.emitters[0].rate = 4.0f;
    s.cfg.emitters[0].force = {6.0f, 2.0f};
    s.cfg.splats = {test::step_splat(0.0f, 2)};
    const auto [ref, dye, vel] = test::step_with_reference(*this, s.cfg, s.dt, 10);
    double peak_u = 0;
    for (double x : ref.u) peak_u = std::max(peak_u, std::abs(x));
    REQUIRE(peak_u > 0.1);
    CHECK(max_diff(vel, 0, ref.u) < 2e-4 * std::max(1.0, peak_u));
    CHECK(max_diff(vel, 1, ref.v) < 2e-4 * std::max(1.0, peak_u));
    for (int l = 0; l < 3; ++l) CHECK(max_diff(dye, l, ref.dye[std::size_t(l)]) < 4e-4);
    // The splat's dye (layer c, no source after step 0) keeps its total through the advections;
    // its diffusion (Jacobi-free red-black GS) changes it by < 1e-4 per solve.
    const double total = reference::fluid_sum(s.g, plane_of(dye, 2, s.g.cells()));
    const double ref_total = reference::fluid_sum(s.g, ref.dye[2]);
    CHECK(std::abs(total / ref_total - 1) < 1e-4);
}
