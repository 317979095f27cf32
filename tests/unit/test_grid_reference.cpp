// Tests of the CPU reference itself (engine/reference): conservation, analytic solutions and
// the discrete maximum principle, so that GPU-vs-reference comparisons compare against
// something known to be right. Tolerances are stated next to each assertion.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "support/analytic.hpp"
#include "support/grid.hpp"
#include "reference/grid_reference.hpp"

using namespace slosh;
using namespace slosh::reference;
using namespace slosh::test;

namespace {

const double kPi = std::numbers::pi;

// A 40 × 32 grid (h = 1/32) with a box and a circle obstacle.
GridConfig obstacle_config() {
    GridConfig cfg;
    cfg.width = 40;
    cfg.height = 32;
    Obstacle box;
    box.min = {0.30f, 0.20f};
    box.max = {0.45f, 0.55f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.85f, 0.60f};
    circle.radius = 0.12f;
    cfg.obstacles = {box, circle};
    return cfg;
}

double relative_sum_change(const Grid<double>& g, const Plane<double>& x, const Plane<double>& x0) {
    return std::abs(fluid_sum(g, x) - fluid_sum(g, x0)) / std::abs(fluid_sum(g, x0));
}

}  // namespace

TEST_CASE("Jacobi diffusion with closed walls conserves each plane's sum", "[reference]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(7);
    // Three planes with weak, moderate and strong diffusion (a = κ·dt/h²).
    for (const double a : {0.1, 2.0, 50.0}) {
        const Plane<double> x0 = random_plane(g, rng, 0.0, 1.0);
        for (const int iterations : {1, 7, 40}) {
            Plane<double> x;
            diffuse(g, PlaneKind::Scalar, x, x0, a, iterations, Solver::Jacobi);
            INFO("a = " << a << ", iterations = " << iterations);
            // Exact in arithmetic (docs/kernels.md); ~1e-15 measured from rounding. 1e-12.
            CHECK(relative_sum_change(g, x, x0) <= 1e-12);
            CHECK(max_solid_abs(g, x) == 0.0);   // solid cells are never written
        }
    }
}

TEST_CASE("Red-black Gauss-Seidel diffusion conserves the sum only as it converges",
          "[reference]") {
    // A GS iteration is not conservative: after both half-sweeps the odd cells satisfy the
    // equations, and the sum is off by the residual left on the even cells. That residual,
    // and with it the sum error, goes to 0 as the solve converges.
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(8);
    const Plane<double> x0 = random_plane(g, rng, 0.0, 1.0);
    const double a = 1.0;
    double previous = INFINITY;
    for (const int iterations : {1, 5, 20, 80, 200}) {
        Plane<double> x;
        diffuse(g, PlaneKind::Scalar, x, x0, a, iterations, Solver::RedBlackGaussSeidel);
        const double err = relative_sum_change(g, x, x0);
        INFO("iterations = " << iterations << ", relative sum change = " << err);
        // Measured 1.3e-3, 2.0e-4, 7.9e-7, then rounding (~1e-15) from 80 iterations on.
        if (iterations == 1) CHECK(err > 1e-4);        // one iteration: clearly not conserved
        if (iterations <= 20) CHECK(err < previous);   // shrinks with the residual
        if (iterations >= 80) CHECK(err <= 1e-12);     // converged: conserved to rounding
        previous = err;
    }
}

TEST_CASE("A Gaussian blob diffuses as the heat kernel predicts", "[reference]") {
    // 127² cells on the unit square (h = 1/127) so that the blob centre (0.5, 0.5) is a
    // cell centre. s0 = 0.05 grows to s = 0.08 at T = 125·dt: the blob's edge is 0.5 / 0.08
    // = 6.25 σ from the walls (tails ~e^-19.5), so the walls do not matter.
    const Grid<double> g(127, 127, 1.0 / 127);
    const analytic::HeatKernel heat{{0.5, 0.5}, 1.0, 0.05, 1e-3};
    const double dt = 1.0 / 64;
    const int steps = 125;
    const double a = heat.kappa * dt / (g.h * g.h);   // 0.252
    // Jacobi contracts the error by 4a/(1+4a) = 0.5 per iteration: 60 reach 1e-18.
    const int iterations = 60;

    Plane<double> x = analytic::sample(g, [&](glm::dvec2 p) { return heat(p, 0.0); });
    for (int n = 0; n < steps; ++n) {
        const Plane<double> x0 = x;
        diffuse(g, PlaneKind::Scalar, x, x0, a, iterations, Solver::Jacobi);
    }
    const double T = steps * dt;

    // Peak: first-order perturbation of the Fourier symbol, weighted by the final spectrum,
    // predicts a relative excess of κT·h²/(2s⁴) = 1.45e-3 (5-point Laplacian, O(h²)) plus
    // 4κ²T·dt/s⁴ = 2.9e-3 (implicit Euler, O(dt)); both under-damp, so the peak is high.
    // Measured +4.46e-3. Bound: positive and below 1e-2.
    const double peak_error = x[g.idx(64, 64)] / heat.peak(T) - 1;
    INFO("peak relative error " << peak_error);
    CHECK(peak_error > 0);
    CHECK(peak_error < 1e-2);
    // Whole field: the largest pointwise error is at the peak; 1e-2 of the peak.
    CHECK(analytic::max_error(g, x, [&](glm::dvec2 p) { return heat(p, T); }) <
          1e-2 * heat.peak(T));

    // Variance: the second moment of the lattice operator (I − a∇²_h)⁻¹ grows by exactly
    // 2κ·dt per axis per step, so only solver convergence and walls remain (measured
    // −3.9e-9, from the e^-19.5 tails). Bound 1e-7.
    double mass = 0, mean = 0, var = 0;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            mass += x[g.idx(i, j)];
            mean += x[g.idx(i, j)] * analytic::cell_centre(g, i, j).x;
        }
    mean /= mass;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const double d = analytic::cell_centre(g, i, j).x - mean;
            var += x[g.idx(i, j)] * d * d;
        }
    var /= mass;
    INFO("variance relative error " << var / heat.variance(T) - 1);
    CHECK(std::abs(var / heat.variance(T) - 1) < 1e-7);
}

TEST_CASE("Advection keeps a constant field constant, obstacles included", "[reference]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(9);
    const Plane<double> u = random_plane(g, rng, -1.0, 1.0), v = random_plane(g, rng, -1.0, 1.0);
    const Plane<double> c = analytic::sample(g, [](glm::dvec2) { return 0.7; });
    // Traces of up to 3 and up to 100 cells (h = 1/32): next to walls, into obstacles.
    for (const double dt : {3.0 / 32, 100.0 / 32}) {
        Plane<double> x;
        advect(g, x, c, u, v, dt);
        INFO("dt = " << dt);
        // Renormalised fluid taps give Σw·0.7 / Σw: rounding only (~1e-16). Bound 1e-14;
        // without the renormalisation cells beside walls would be off by O(0.1).
        CHECK(analytic::max_error(g, x, [](glm::dvec2) { return 0.7; }) <= 1e-14);
        CHECK(max_solid_abs(g, x) == 0.0);
    }
}

TEST_CASE("Semi-Lagrangian advection creates no new extrema, even at 100x CFL",
          "[reference]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(10);
    Plane<double> x = random_plane(g, rng, -1.0, 2.0);
    const double lo = fluid_min(g, x), hi = fluid_max(g, x);
    for (int n = 0; n < 5; ++n) {
        const Plane<double> u = random_plane(g, rng, -1.0, 1.0);
        const Plane<double> v = random_plane(g, rng, -1.0, 1.0);
        const double umax = std::max(fluid_max(g, u), -fluid_min(g, u));
        const double dt = 100 * g.h / umax;   // CFL limit is dt = h / max|u|
        const Plane<double> x0 = x;
        advect(g, x, x0, u, v, dt);
        // Every value is a convex combination of old values: bounds hold to rounding.
        // Tolerance 1e-12 on values in [−1, 2].
        CHECK(fluid_min(g, x) >= lo - 1e-12);
        CHECK(fluid_max(g, x) <= hi + 1e-12);
    }
}

TEST_CASE("The monotone cubic reproduces linear data and stays within its 2x2 taps", "[reference][advection]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> at(0.5, 40.5), aty(0.5, 32.5);
    // A linear function: Fritsch-Carlson slopes are the exact slope, so the cubic is exact
    // (to rounding, 1e-12) wherever its 16 taps are fluid, and bilinear (also exact) elsewhere.
    const Plane<double> lin = analytic::sample(g, [](glm::dvec2 p) { return 0.3 + 2.0 * p.x - 1.5 * p.y; });
    auto exact = [&](double x, double y) { return 0.3 + 2.0 * (x - 0.5) * g.h - 1.5 * (y - 0.5) * g.h; };
    int cubic_points = 0;
    for (int k = 0; k < 2000; ++k) {
        const double x = at(rng), y = aty(rng);
        const int i0 = int(std::floor(x)), j0 = int(std::floor(y));
        bool fluid16 = i0 >= 1 && j0 >= 1 && i0 + 2 <= g.W + 1 && j0 + 2 <= g.H + 1;
        for (int dj = -1; dj <= 2 && fluid16; ++dj)
            for (int di = -1; di <= 2; ++di) fluid16 = fluid16 && !g.is_solid(i0 + di, j0 + dj);
        if (!fluid16) continue;
        ++cubic_points;
        CHECK(std::abs(sample(g, lin, x, y, Interpolation::MonotoneCubic) - exact(x, y)) < 1e-12);
    }
    CHECK(cubic_points > 1000);
    // Rough data: the value lies within the min/max of the four bilinear taps (no overshoot).
    const Plane<double> rough = random_plane(g, rng, -1.0, 2.0);
    int over = 0;
    for (int k = 0; k < 2000; ++k) {
        const double x = at(rng), y = aty(rng);
        const int i0 = int(std::floor(x)), j0 = int(std::floor(y));
        double lo = INFINITY, hi = -INFINITY;
        for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di)
                if (!g.is_solid(i0 + di, j0 + dj)) {
                    lo = std::min(lo, rough[std::size_t(g.idx(i0 + di, j0 + dj))]);
                    hi = std::max(hi, rough[std::size_t(g.idx(i0 + di, j0 + dj))]);
                }
        if (lo > hi) continue;
        const double value = sample(g, rough, x, y, Interpolation::MonotoneCubic);
        over += value < lo - 1e-12 || value > hi + 1e-12;
    }
    CHECK(over == 0);
}

TEST_CASE("Limited MacCormack and BFECC create no new extrema and conserve_total hits its total", "[reference][advection]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(32);
    Plane<double> x = random_plane(g, rng, 0.0, 1.0);
    const double lo = fluid_min(g, x), hi = fluid_max(g, x);
    for (Advection a : {Advection::MacCormack, Advection::Bfecc})
        for (Interpolation i : {Interpolation::Linear, Interpolation::MonotoneCubic}) {
            const Plane<double> u = random_plane(g, rng, -1.0, 1.0), v = random_plane(g, rng, -1.0, 1.0);
            Plane<double> out;
            advect(g, out, x, u, v, 3 * g.h, AdvectScheme{a, i});   // traces of up to 3 cells
            // Every value is clamped into (or, near solids, a convex combination of) old values.
            CHECK(fluid_min(g, out) >= lo - 1e-12);
            CHECK(fluid_max(g, out) <= hi + 1e-12);
            CHECK(max_solid_abs(g, out) == 0.0);
            const double before = fluid_sum(g, x);
            CHECK(std::abs(fluid_sum(g, out) - before) > 1e-6 * before);   // advection alone does not keep it
            conserve_total(g, out, before);
            CHECK(std::abs(fluid_sum(g, out) - before) < 1e-12 * before);
        }
}

TEST_CASE("Projection removes divergence, more with more iterations", "[reference]") {
    // On 24² cells of the unit square: u = ∇φ + w with φ = cos(πx)cos(πy) (purely divergent,
    // no normal flow on the walls) and w the Taylor–Green field (discretely divergence-free).
    const Grid<double> g(24, 24, 1.0 / 24);
    const analytic::TaylorGreen tg{1.0, 1.0, 0.0};
    const Plane<double> u0 = analytic::sample(g, [&](glm::dvec2 p) {
        return -kPi * std::sin(kPi * p.x) * std::cos(kPi * p.y) + tg.u(p, 0);
    });
    const Plane<double> v0 = analytic::sample(g, [&](glm::dvec2 p) {
        return -kPi * std::cos(kPi * p.x) * std::sin(kPi * p.y) + tg.v(p, 0);
    });
    Plane<double> div;
    divergence(g, u0, v0, div);
    const double div0 = fluid_norm(g, div);

    for (const Solver solver : {Solver::Jacobi, Solver::RedBlackGaussSeidel}) {
        double previous = div0;
        for (const int iterations : {10, 40, 160, 640, 2560}) {
            Plane<double> u = u0, v = v0;
            project(g, u, v, iterations, solver);
            divergence(g, u, v, div);
            const double remaining = fluid_norm(g, div);
            INFO("solver " << int(solver) << ", iterations " << iterations << ", reduction "
                           << div0 / remaining);
            // Monotone: non-increasing, with 1e-9 relative slack for rounding once the solve
            // has converged to the discretisation floor.
            CHECK(remaining <= previous * (1 + 1e-9));
            previous = remaining;
        }
        // The floor: the compact 5-point pressure Laplacian is not div∘grad of the 2h-wide
        // central differences, so even the exact pressure leaves O(h²) divergence (measured
        // reduction 234x at 24², 104x at 16², 415x at 32²). Required: at least 100x.
        CHECK(div0 / previous >= 100);
    }
}

TEST_CASE("The Taylor-Green vortex decays at the viscous rate under vel_step", "[reference]") {
    // 64² cells on the unit square, ν = 0.01, dt = 0.02, T = 2 (100 steps): amplitude
    // exp(−2νk²T) = 0.674. The sampled field is an exact eigenfunction of the discrete
    // diffusion and discretely divergence-free, so the error budget is:
    //  - implicit Euler, O(dt): 1/(1+z) vs e^-z with z = 2νπ²dt per step: +7.8e-4;
    //  - 5-point Laplacian, O(h²): the rate is low by π²h²/12: +8e-5;
    //  - semi-Lagrangian bilinear interpolation adds a numerical viscosity ~ |u|·h·(1−c)/2,
    //    O(U·h): with U = 0.05 (Re = 5) ~1.6% of ν, i.e. about −6e-3 on the amplitude.
    // 60 Jacobi diffusion iterations (contraction 0.77 each) make the solve's bias negligible.
    const Grid<double> g(64, 64, 1.0 / 64);
    const double nu = 0.01, dt = 0.02;
    const int steps = 100;
    const double T = steps * dt;

    auto run = [&](double U) {
        const analytic::TaylorGreen tg{U, 1.0, nu};
        Plane<double> u = analytic::sample(g, [&](glm::dvec2 p) { return tg.u(p, 0); });
        Plane<double> v = analytic::sample(g, [&](glm::dvec2 p) { return tg.v(p, 0); });
        const Plane<double> u1 = u, v1 = v;
        for (int n = 0; n < steps; ++n) vel_step(g, u, v, nu, dt, 60, 40, Solver::Jacobi);
        double energy0 = 0, energy = 0, overlap = 0;
        for (int c = 0; c < g.cells(); ++c) {
            energy0 += u1[c] * u1[c] + v1[c] * v1[c];
            energy += u[c] * u[c] + v[c] * v[c];
            overlap += u[c] * u1[c] + v[c] * v1[c];
        }
        // Relative errors of the amplitude (projection on the initial mode) and energy.
        return std::pair{overlap / energy0 / tg.amplitude(T) - 1,
                         energy / energy0 / tg.energy_ratio(T) - 1};
    };

    SECTION("slow vortex: implicit diffusion alone (U = 0.001)") {
        const auto [amplitude_error, energy_error] = run(0.001);
        INFO("amplitude " << amplitude_error << ", energy " << energy_error);
        // Budget +8.6e-4 (measured +7.4e-4): positive and below 1.5e-3; energy twice that.
        CHECK(amplitude_error > 0);
        CHECK(amplitude_error < 1.5e-3);
        CHECK(std::abs(energy_error) < 3e-3);
    }
    SECTION("moving vortex: advection and projection too (U = 0.05)") {
        const auto [amplitude_error, energy_error] = run(0.05);
        INFO("amplitude " << amplitude_error << ", energy " << energy_error);
        // Budget ≈ −5e-3 (measured −6.2e-3): within 1e-2; energy within 2e-2.
        CHECK(std::abs(amplitude_error) < 1e-2);
        CHECK(std::abs(energy_error) < 2e-2);
    }
}

TEST_CASE("Solid cells stay exactly 0 through GridSolver steps", "[reference]") {
    GridConfig cfg = obstacle_config();
    cfg.viscosity = 1e-3f;
    cfg.layers = {DyeLayer{"a", glm::vec3(1.0f), 1e-3f}, DyeLayer{"b", glm::vec3(1.0f), 0.0f}};
    // Sources centred on the obstacles and a wall, so they overlap solid cells.
    Splat splat;
    splat.position = {0.375f, 0.4f};
    splat.radius = 0.1f;
    splat.layer = 0;
    splat.amount = 1.0f;
    splat.velocity = {2.0f, -1.0f};
    Emitter emitter;
    emitter.position = {0.85f, 0.02f};
    emitter.radius = 0.15f;
    emitter.layer = 1;
    emitter.rate = 5.0f;
    emitter.force = {0.0f, 20.0f};
    cfg.splats = {splat};
    cfg.emitters = {emitter};
    for (const Solver solver : {Solver::Jacobi, Solver::RedBlackGaussSeidel}) {
        cfg.solver = solver;
        REQUIRE(cfg.has_velocity());
        GridSolver<double> sim(cfg, 1.0 / 60);
        for (int n = 0; n < 10; ++n) sim.step();
        const Grid<double>& g = sim.grid();
        // Exactly 0 (no tolerance): solid cells are never written.
        CHECK(max_solid_abs(g, sim.u) == 0.0);
        CHECK(max_solid_abs(g, sim.v) == 0.0);
        for (const Plane<double>& d : sim.dye) CHECK(max_solid_abs(g, d) == 0.0);
        // ...while the fluid did move and carry dye (the test is not vacuous).
        CHECK(fluid_norm(g, sim.v) > 0.1);
        for (const Plane<double>& d : sim.dye) CHECK(fluid_sum(g, d) > 1.0);
    }
}

TEST_CASE("GridSolver applies splats once and emitters while start <= t < stop",
          "[reference]") {
    // No force and no splat velocity: nothing moves, and Jacobi diffusion conserves dye, so
    // the total is exactly what the sources put in. dt = 1/32 and the radius 1/8 are exact in
    // float and double, so the times and weights are the same for the scene and this test.
    GridConfig cfg;
    cfg.width = cfg.height = 32;
    cfg.layers = {DyeLayer{"dye", glm::vec3(1.0f), 1e-3f}};
    Obstacle box;   // under the sources: they must skip its cells
    box.min = {0.45f, 0.3f};
    box.max = {0.6f, 0.5f};
    cfg.obstacles = {box};
    Splat splat;
    splat.time = 0.05f;   // first step with t >= 0.05: t = 2/32
    splat.position = {0.5f, 0.5f};
    splat.radius = 0.125f;
    splat.layer = 0;
    splat.amount = 2.0f;
    Emitter emitter;
    emitter.position = {0.5f, 0.5f};
    emitter.radius = 0.125f;
    emitter.layer = 0;
    emitter.rate = 3.0f;
    emitter.start = 0.1f;   // active at t = 4/32, 5/32, 6/32
    emitter.stop = 0.2f;
    cfg.splats = {splat};
    cfg.emitters = {emitter};

    const double dt = 1.0 / 32;
    GridSolver<double> sim(cfg, dt);
    Plane<double> unit(std::size_t(sim.grid().cells()), 0.0);
    add_source(sim.grid(), unit, glm::dvec2(0.5, 0.5), 0.125, 1.0);
    const double weight = fluid_sum(sim.grid(), unit);   // Σw for this position and radius

    const double expected[] = {0, 0, 2, 2, 2 + 3 * dt, 2 + 6 * dt, 2 + 9 * dt, 2 + 9 * dt};
    for (const double total : expected) {
        sim.step();
        INFO("after step to t = " << sim.time());
        // Sources and conserving Jacobi diffusion only: rounding (~1e-15). Bound 1e-12.
        CHECK(std::abs(fluid_sum(sim.grid(), sim.dye[0]) - total * weight) <= 1e-12 * weight);
        CHECK(max_solid_abs(sim.grid(), sim.dye[0]) == 0.0);   // exactly: no advection resets it
    }
    CHECK(sim.time() == 8 * dt);
}

// docs/kernels.md "Diffusion: the sweeps a solve needs": after n sweeps from x0, Jacobi and
// red-black alike, ||x_n - x*||_inf <= 8a (4a / (1 + 4a))^n ||x0||_inf, for every plane kind's
// ghosts (copied scalars, reflected u and v) with walls and obstacles. x* is the solve run to
// convergence (400 sweeps: rho^400 < 1e-170 at the largest a here).
TEST_CASE("the diffusion sweeps' a-priori error bound holds for Jacobi and red-black on every plane kind", "[reference]") {
    const Grid<double> g(obstacle_config());
    std::mt19937 rng(21);
    for (const Solver solver : {Solver::Jacobi, Solver::RedBlackGaussSeidel})
        for (const PlaneKind kind : {PlaneKind::Scalar, PlaneKind::U, PlaneKind::V})
            for (const double a : {1e-4, 1e-3, 1e-2, 0.068, 0.15}) {
                const Plane<double> x0 = random_plane(g, rng, -1.0, 1.0);
                double x0_max = 0;
                for (double x : x0) x0_max = std::max(x0_max, std::abs(x));
                Plane<double> converged;
                diffuse(g, kind, converged, x0, a, 400, solver);
                const double rho = 4 * a / (1 + 4 * a);
                double bound = 8 * a * x0_max;
                for (int n = 1; n <= 20; ++n) {
                    bound *= rho;
                    if (bound < 1e-13) break;   // below double's rounding of the sums
                    Plane<double> x;
                    diffuse(g, kind, x, x0, a, n, solver);
                    double err = 0;
                    for (std::size_t c = 0; c < x.size(); ++c) err = std::max(err, std::abs(x[c] - converged[c]));
                    INFO((solver == Solver::Jacobi ? "Jacobi" : "red-black") << ", kind " << int(kind) << ", a " << a << ", "
                                                                             << n << " sweeps: error " << err << ", bound " << bound);
                    CHECK(err <= bound);
                    // Not vacuous: the first sweep's error is within 10x of the bound (measured
                    // 1.4-4.3x on these random planes, 2026-12-17).
                    if (n == 1) CHECK(err >= bound / 10);
                }
            }
}

TEST_CASE("the diffusion rule takes the sweeps its bound needs, Stam's fixed count at tolerance 0", "[reference]") {
    GridConfig cfg;   // the default tolerance, 2^-24
    cfg.width = 128;
    cfg.height = 64;
    cfg.cell_size = 0.015625f;   // the default scene's grid
    const double dt = 1.0 / 60;
    CHECK(cfg.diffusion_sweeps(1e-5, dt) == 2);   // its air: a = 6.8e-4
    CHECK(cfg.diffusion_sweeps(4e-6, dt) == 2);   // its steam: a = 2.7e-4
    // The fewest n with 8a rho^n <= 2^-24, checked against the formula for a spread of a.
    for (const double a : {1e-6, 1e-4, 1e-3, 1e-2, 0.068, 0.1, 0.15, 0.18, 1.0, 50.0}) {
        const double k = a * double(cfg.h()) * double(cfg.h()) / dt, rho = 4 * a / (1 + 4 * a);
        const int n = cfg.diffusion_sweeps(k, dt);
        INFO("a " << a << ": " << n << " sweeps");
        CHECK(n >= 1);
        CHECK(n <= cfg.diffusion_iterations);
        if (n < cfg.diffusion_iterations) CHECK(8 * a * std::pow(rho, n) <= 0x1p-24 * (1 + 1e-9));
        if (n > 1) CHECK(8 * a * std::pow(rho, n - 1) > 0x1p-24 * (1 - 1e-9));   // the fewest
    }
    CHECK(cfg.diffusion_sweeps(1.0 * double(cfg.h()) * double(cfg.h()) / dt, dt) == 20);   // a = 1: the cap
    GridConfig stam;
    apply_grid_preset(stam, GridPreset::Stam2003);
    CHECK(stam.diffusion_tolerance == 0.0f);
    CHECK(stam.diffusion_sweeps(1e-5, dt) == 20);
    // The dye pass: the most any diffusing layer needs; none diffusing: the cap (no pass runs).
    cfg.layers = {{"slow", {1, 1, 1}, 1e-7f}, {"still", {1, 1, 1}, 0.0f}, {"fast", {1, 1, 1}, 4e-2f}};
    CHECK(cfg.dye_diffusion_sweeps(dt) == std::max(cfg.diffusion_sweeps(1e-7, dt), cfg.diffusion_sweeps(4e-2, dt)));
    CHECK(cfg.dye_diffusion_sweeps(dt) > cfg.diffusion_sweeps(1e-7, dt));
}
