// The grid's default knobs against Stam's (GridPreset::Stam2003): the headline of
// docs/accuracy.md "Choosing the grid knobs" — at no more dispatches per step, several times
// less error on a decaying vortex with a known answer. The full error-against-cost sweep is
// `slosh-bench accuracy` (bench/accuracy.cpp), not a test.
#include <catch2/catch.hpp>

#include <cmath>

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

struct VortexRun {
    double error = 0;              // relative L2 of (u, v) against the analytic decay
    std::uint32_t dispatches = 0;  // per step, exact
};

// The two velocity cases of docs/accuracy.md, each with a known answer, on n^2 stepped `steps`
// times at dt 1/60 with the knobs of `cfg` (size, viscosity and obstacles set here):
// Vortex, a viscous Taylor-Green vortex (one cell on the unit box, U 0.5 m/s, nu 1e-3 m^2/s)
// decaying as exp(-2 nu k^2 t); Obstacle, the inviscid Taylor-Green flow of 2 x 2 cells with
// its top-right cell a solid box, whose faces are streamlines, so the flow is steady.
enum class Case { Vortex, Obstacle };

VortexRun taylor_green(gpu::Context& ctx, const gpu::Buffer& status, GridConfig cfg, int n, int steps,
                       Case which = Case::Vortex) {
    cfg.width = cfg.height = n;
    cfg.viscosity = which == Case::Vortex ? 1e-3f : 0.0f;
    cfg.emitters = {dormant_force()};
    if (which == Case::Obstacle) {
        Obstacle box;
        box.min = {0.5f, 0.5f};
        box.max = {1.0f, 1.0f};
        cfg.obstacles = {box};
    }
    const double dt = 1.0 / 60;
    const analytic::TaylorGreen tg{0.5, which == Case::Vortex ? 1.0 : 0.5, double(cfg.viscosity)};
    const reference::Grid<double> g(cfg);
    const bool mac = cfg.layout == GridLayout::Mac;
    // The exact field where the layout keeps it: cell centres, or the faces (solid faces 0).
    auto exact = [&](double t) {
        auto fu = [&](glm::dvec2 p) { return tg.u(p, t); };
        auto fv = [&](glm::dvec2 p) { return tg.v(p, t); };
        if (mac) return analytic::sample_faces(g, fu, fv);
        return std::make_pair(analytic::sample(g, fu), analytic::sample(g, fv));
    };
    const auto [u0, v0] = exact(0);
    grid::GridFluid fluid(ctx, cfg, float(dt), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    VortexRun r;
    ctx.run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        rec.pass("test");
        for (int k = 0; k < steps; ++k) fluid.record_step(rec, k * dt, k);
        r.dispatches = rec.dispatch_count() / std::uint32_t(steps);
        rec.to_host();
    });
    const double T = steps * dt;
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const Plane<double> u = plane_of(vel, 0, g.cells()), v = plane_of(vel, 1, g.cells());
    // Relative L2 of (u, v) over what the layout stores (solid cells and faces hold 0 in both).
    const auto [ue, ve] = exact(T);
    double num = 0, den = 0;
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!mac && g.solid[c]) continue;
            num += (u[c] - ue[c]) * (u[c] - ue[c]) + (v[c] - ve[c]) * (v[c] - ve[c]);
            den += ue[c] * ue[c] + ve[c] * ve[c];
        }
    r.error = std::sqrt(num / den);
    return r;
}

// Stam's settings and the defaults on one case and layout at 64^2, 100 steps: the defaults'
// error at least kRatio times smaller (the issue asks 10), at no more dispatches per step.
void check_defaults_beat_stam(gpu::Context& ctx, const gpu::Buffer& status, Case which, GridLayout layout) {
    constexpr double kRatio = 40.0;
    GridConfig stam;
    apply_grid_preset(stam, GridPreset::Stam2003);
    stam.layout = layout;
    GridConfig defaults;
    defaults.layout = layout;
    const VortexRun s = taylor_green(ctx, status, stam, 64, 100, which);
    const VortexRun d = taylor_green(ctx, status, defaults, 64, 100, which);
    INFO("Stam: error " << s.error << ", " << s.dispatches << " dispatches/step; defaults: error " << d.error << ", "
                        << d.dispatches << " dispatches/step; ratio " << s.error / d.error);
    CHECK(d.dispatches <= s.dispatches);
    CHECK(d.error * kRatio <= s.error);
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "the grid defaults beat Stam's settings on a decaying vortex at no more dispatches",
                 "[physics][grid][defaults]") {
    // 64^2, 100 steps (CFL 0.53): Stam's cold Jacobi leaves the low-mode pressure unsolved
    // (error 0.189); the warm start solves it across steps and MacCormack halves what the
    // semi-Lagrangian smoothing adds (0.0188 with Stam's split); the advection-reflection split
    // removes most of the projection's energy loss (0.00695), and MacCormack's correction kept
    // up to the walls (ghost-filled taps) most of the rest (0.00243: 78x).
    check_defaults_beat_stam(*ctx, status, Case::Vortex, GridLayout::Collocated);
}

TEST_CASE_METHOD(test::GpuFixture, "the grid defaults beat Stam's settings on the steady flow round an obstacle at no more dispatches",
                 "[physics][grid][defaults]") {
    // 64^2, 100 steps: Stam's settings leave 0.241. With the reflection the defaults left 0.0491,
    // most of it in the first row of cells along the walls and the box, where MacCormack fell
    // back to the semi-Lagrangian trace (53 % of the squared error there in the double
    // reference); with the ghost-filled taps 0.00335 (6 % there; 72x).
    check_defaults_beat_stam(*ctx, status, Case::Obstacle, GridLayout::Collocated);
}

TEST_CASE_METHOD(test::GpuFixture, "on the MAC layout the defaults beat Stam's settings round the obstacle at no more dispatches",
                 "[physics][grid][defaults][mac]") {
    // Stam's knobs on MAC leave 0.241 (as collocated); the defaults left 0.0317, renormalising
    // away the faces inside the box; with those faces holding their ghosts 0.00347 (69x), the
    // collocated layout's 0.00335, at 75 dispatches a step against Stam's 87.
    check_defaults_beat_stam(*ctx, status, Case::Obstacle, GridLayout::Mac);
}

TEST_CASE_METHOD(test::GpuFixture, "grid preset stam2003 reproduces the old defaults' step exactly", "[physics][grid][defaults]") {
    // Stam's knobs set one by one and through the preset give the same field, bit for bit.
    GridConfig by_hand;
    by_hand.solver = Solver::Jacobi;
    by_hand.pressure_iterations = 40;
    by_hand.pressure_warm_start = false;
    by_hand.diffusion_iterations = 20;
    by_hand.diffusion_tolerance = 0.0f;   // all 20 sweeps in every solve
    by_hand.advection = Advection::SemiLagrangian;
    by_hand.interpolation = Interpolation::Linear;
    by_hand.velocity_step = VelocityStep::Stam;
    GridConfig preset;
    apply_grid_preset(preset, GridPreset::Stam2003);
    const VortexRun a = taylor_green(*ctx, status, by_hand, 16, 5);
    const VortexRun b = taylor_green(*ctx, status, preset, 16, 5);
    CHECK(a.error == b.error);
    CHECK(a.dispatches == b.dispatches);
}
