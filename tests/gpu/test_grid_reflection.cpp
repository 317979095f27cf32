// grid.velocity_step "reflection": Zehnder, Narain & Thomaszewski's (2018) advection-reflection
// split (docs/kernels.md "Velocity step") against the double reference on both layouts, and
// against Stam's split on the analytic cases of docs/accuracy.md.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "support/analytic.hpp"
#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"
#include "reference/grid_reference.hpp"
#include "slosh/scene.hpp"

using namespace slosh;
using reference::Plane;
using test::max_diff;
using test::to_float;

namespace {

// tests/gpu/test_grid_kernels.cpp's scene grid: 24x20, a box and a circle, viscosity, a
// diffusing and a conserved layer, an emitter of dye and force from step 0.
GridConfig scene_grid(GridLayout layout) {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);
    g.layout = layout;
    g.velocity_step = VelocityStep::Reflection;
    g.width = 24;
    g.height = 20;
    g.viscosity = 2e-3f;
    g.diffusion_iterations = 9;
    g.pressure_iterations = 13;
    g.layers = {{"a", {1, 0, 0}, 1e-3f}, {"b", {0, 0, 1}, 0.0f}};
    g.layers[1].conserve = true;
    g.obstacles = test::box_and_circle();
    Emitter e;
    e.position = {0.2f, 0.2f};
    e.radius = 0.05f;
    e.force = {6.0f, 2.0f};
    e.layer = 0;
    e.rate = 4.0f;
    g.emitters = {e};
    g.splats = {test::step_splat(0.2f, 1)};   // step 4
    return g;
}

struct Run {
    double error = 0;    // relative L2 of (u, v) against the exact field at the end
    double energy = 0;   // kinetic energy at the end over the exact field's
};

// A Taylor-Green flow (docs/accuracy.md "Choosing the grid knobs") stepped on the GPU with the
// defaults' knobs and the given split, collocated.
Run taylor_green(gpu::Context& ctx, const std::function<void(const std::function<void(gpu::Recorder&)>&)>& run, int n,
                 const analytic::TaylorGreen& tg, const std::vector<Obstacle>& obstacles, VelocityStep split) {
    GridConfig cfg;   // the defaults: Jacobi 30 warm, MacCormack
    cfg.width = cfg.height = n;
    cfg.viscosity = float(tg.nu);
    cfg.obstacles = obstacles;
    cfg.emitters = {test::dormant_force()};
    cfg.velocity_step = split;
    const reference::Grid<double> g(cfg);
    const double dt = 1.0 / 60;
    const int steps = 100;
    const Plane<double> u0 = analytic::sample(g, [&](glm::dvec2 p) { return tg.u(p, 0); });
    const Plane<double> v0 = analytic::sample(g, [&](glm::dvec2 p) { return tg.v(p, 0); });
    grid::GridFluid fluid(ctx, cfg, float(dt), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    run([&](gpu::Recorder& rec) {
        for (int k = 0; k < steps; ++k) fluid.record_step(rec, k * dt, k);
    });
    const double a = tg.amplitude(steps * dt);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const std::size_t cells = u0.size();
    double num = 0, den = 0, e = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        if (g.solid[c]) continue;
        const double du = double(vel[c]) - a * u0[c], dv = double(vel[cells + c]) - a * v0[c];
        num += du * du + dv * dv;
        den += a * a * (u0[c] * u0[c] + v0[c] * v0[c]);
        e += double(vel[c]) * vel[c] + double(vel[cells + c]) * vel[cells + c];
    }
    return {std::sqrt(num / den), e / den};
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "reflection velocity steps match the reference GridSolver on both layouts",
                 "[kernels][grid][reflection]") {
    struct Case {
        GridLayout layout;
        Solver solver;
        bool warm;
        Advection advection;
        Interpolation interp;
        Backtrace trace;
        int rounds = 1;
        int width = 24, height = 20;
    };
    // Jacobi diffusion with MacCormack: the ring of four velocity buffers; red-black with Stam's
    // advect: three; multigrid above its tail with increments (MAC): the rounds' summed pressure.
    const Case c = GENERATE(
        Case{GridLayout::Collocated, Solver::Jacobi, false, Advection::SemiLagrangian, Interpolation::Linear, Backtrace::Euler},
        Case{GridLayout::Collocated, Solver::Jacobi, true, Advection::MacCormack, Interpolation::Linear, Backtrace::Euler},
        Case{GridLayout::Collocated, Solver::RedBlackGaussSeidel, true, Advection::Bfecc, Interpolation::MonotoneCubic,
             Backtrace::Rk2},
        Case{GridLayout::Mac, Solver::Jacobi, false, Advection::SemiLagrangian, Interpolation::Linear, Backtrace::Euler},
        Case{GridLayout::Mac, Solver::Jacobi, true, Advection::MacCormack, Interpolation::MonotoneCubic, Backtrace::Rk2},
        Case{GridLayout::Mac, Solver::Multigrid, true, Advection::MacCormack, Interpolation::Linear, Backtrace::Euler, 2, 40,
             36});
    INFO("layout " << int(c.layout) << ", solver " << int(c.solver) << ", warm " << c.warm << ", advection "
                   << int(c.advection) << ", interpolation " << int(c.interp) << ", back-trace " << int(c.trace) << ", rounds "
                   << c.rounds);
    GridConfig cfg = scene_grid(c.layout);
    cfg.width = c.width;
    cfg.height = c.height;
    cfg.solver = c.solver;
    cfg.pressure_warm_start = c.warm;
    cfg.advection = c.advection;
    cfg.interpolation = c.interp;
    cfg.backtrace = c.trace;
    cfg.pressure_refinements = c.rounds;
    const reference::Grid<double> g(cfg);
    const float dt = 0.05f;
    const int steps = 10;
    const test::WholeSteps w = test::step_with_reference(*this, cfg, dt, steps);
    const reference::GridSolver<double>& ref = w.ref;
    const std::vector<float>& vel = w.vel;
    const std::vector<float>& dye = w.dye;
    const double peak = std::max(test::fluid_max_abs(g, ref.u), test::fluid_max_abs(g, ref.v));
    REQUIRE(peak > 0.1);                      // the flow is real
    REQUIRE(test::fluid_max_abs(g, ref.dye[1]) > 0.1);    // the splat landed
    // The bound of the Stam-split whole-step tests: 1e-5 of the field's scale after 10 steps.
    CHECK(max_diff(vel, 0, ref.u) < 1e-5 * std::max(1.0, peak));
    CHECK(max_diff(vel, 1, ref.v) < 1e-5 * std::max(1.0, peak));
    for (int l = 0; l < 2; ++l) CHECK(max_diff(dye, l, ref.dye[std::size_t(l)]) < 1e-5);

    // The reflection is not Stam's split: the same scene with it differs by far more.
    GridConfig stam = cfg;
    stam.velocity_step = VelocityStep::Stam;
    reference::GridSolver<double> other(stam, double(dt));
    for (int k = 0; k < steps; ++k) other.step();
    CHECK(max_diff(vel, 0, other.u) > 1e-3 * peak);
}

TEST_CASE_METHOD(test::GpuFixture, "the reflection step lowers the defaults' error and energy loss on the steady obstacle flow and the vortex",
                 "[physics][grid][reflection]") {
    // docs/accuracy.md's cases at 64^2, 100 steps of 1/60 s, the defaults' knobs (Jacobi 30 warm,
    // MacCormack) with either split. Measured (llvmpipe, 2026-12-16): obstacle 0.0804 -> 0.0491,
    // vortex 0.0188 -> 0.0068; bounds with a margin.
    auto runner = [&](const std::function<void(gpu::Recorder&)>& work) { run(work); };
    Obstacle box;
    box.min = {0.5f, 0.5f};
    box.max = {1.0f, 1.0f};
    const analytic::TaylorGreen obstacle{0.5, 0.5, 0.0}, vortex{0.5, 1.0, 1e-3};
    const Run o_stam = taylor_green(*ctx, runner, 64, obstacle, {box}, VelocityStep::Stam);
    const Run o_refl = taylor_green(*ctx, runner, 64, obstacle, {box}, VelocityStep::Reflection);
    const Run v_stam = taylor_green(*ctx, runner, 64, vortex, {}, VelocityStep::Stam);
    const Run v_refl = taylor_green(*ctx, runner, 64, vortex, {}, VelocityStep::Reflection);
    INFO("obstacle error " << o_stam.error << " -> " << o_refl.error << ", energy " << o_stam.energy << " -> "
                           << o_refl.energy << "; vortex error " << v_stam.error << " -> " << v_refl.error << ", energy "
                           << v_stam.energy << " -> " << v_refl.energy);
    CHECK(o_refl.error < 0.7 * o_stam.error);
    CHECK(v_refl.error < 0.5 * v_stam.error);
    // The projection's energy loss (Zehnder et al.'s point): closer to the exact energy.
    CHECK(std::abs(1 - o_refl.energy) < std::abs(1 - o_stam.energy));
    CHECK(std::abs(1 - v_refl.energy) < std::abs(1 - v_stam.energy));
}

TEST_CASE("grid.velocity_step: the reflection by default, Stam's with his preset, read and written back, a bad value named",
          "[scene]") {
    auto d = slosh::parse_scene(R"({"grid": {"size": [8, 8]}})", "v.json");
    REQUIRE(d);
    CHECK(d->grid->velocity_step == VelocityStep::Reflection);
    CHECK(slosh::to_json(*d).find("velocity_step") == std::string::npos);   // existing scenes write as before
    auto off = slosh::parse_scene(R"({"grid": {"size": [8, 8], "velocity_step": "stam"}})", "v.json");
    INFO(off.error());
    REQUIRE(off);
    CHECK(off->grid->velocity_step == VelocityStep::Stam);
    auto back = slosh::parse_scene(slosh::to_json(*off), "back.json");
    REQUIRE(back);
    CHECK(back->grid->velocity_step == VelocityStep::Stam);
    auto preset = slosh::parse_scene(R"({"grid": {"size": [8, 8], "preset": "stam2003"}})", "v.json");
    REQUIRE(preset);
    CHECK(preset->grid->velocity_step == VelocityStep::Stam);
    auto stam = slosh::parse_scene(R"({"grid": {"size": [8, 8], "velocity_step": "reflection", "preset": "stam2003"}})", "v.json");
    REQUIRE(stam);
    CHECK(stam->grid->velocity_step == VelocityStep::Reflection);   // the key beside the preset wins
    auto bad = slosh::parse_scene(R"({"grid": {"size": [8, 8], "velocity_step": "rk3"}})", "t.json");
    REQUIRE_FALSE(bad);
    CHECK(bad.error() == "t.json: grid.velocity_step: \"rk3\" is not a known velocity step; allowed: \"stam\" or \"reflection\"");
}
