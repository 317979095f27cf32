// Dye layers with their own advection scheme and interpolant (grid.layers[i].advection,
// .interpolation): each layer of a mixed scene comes out as it does in a one-layer scene with
// that scheme (the same kernel arithmetic: bitwise), and as the double reference, on both
// layouts; whole steps match the reference GridSolver.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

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

// A 23x19 grid, cell 1/19 m, with a box and a circle (tests/gpu/test_grid_kernels.cpp's); four
// layers: the grid's semi-Lagrangian bilinear, BFECC with the monotone cubic (both layouts)
// and conserved, MacCormack, and the grid's again, so that a group's planes are not contiguous
// and the sharp layers' scratch planes are fewer than the layers.
GridConfig mixed_config(GridLayout layout) {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);
    g.layout = layout;
    g.width = 23;
    g.height = 19;
    g.solver = Solver::RedBlackGaussSeidel;   // no Jacobi diffusion: the scratch is compact
    g.diffusion_iterations = 9;
    g.pressure_iterations = 13;
    g.advection = Advection::SemiLagrangian;
    g.layers = {{"smoke", {1, 1, 1}, 1e-3f}, {"liquid", {0, 0, 1}, 0.0f}, {"ink", {1, 0, 0}, 0.0f},
                {"haze", {0, 1, 0}, 4e-3f}};
    g.layers[1].advection = Advection::Bfecc;
    g.layers[1].interpolation = Interpolation::MonotoneCubic;
    g.layers[1].conserve = true;
    g.layers[2].advection = Advection::MacCormack;
    g.obstacles = test::box_and_circle();
    g.emitters = {test::dormant_force()};
    return g;
}

// The same grid with layer l alone, its scheme and interpolant the grid's.
GridConfig one_layer(const GridConfig& mixed, std::size_t l) {
    GridConfig g = mixed;
    g.advection = mixed.advection_of_layer(l);
    g.interpolation = mixed.interpolation_of_layer(l);
    g.layers = {mixed.layers[l]};
    g.layers[0].advection.reset();
    g.layers[0].interpolation.reset();
    return g;
}

Plane<double> rounded(const Plane<double>& p) {
    Plane<double> r(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) r[k] = double(float(p[k]));
    return r;
}

bool same_bits(const std::vector<float>& a, std::size_t a_plane, const std::vector<float>& b, std::size_t cells) {
    return std::memcmp(a.data() + a_plane * cells, b.data(), cells * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "each dye layer advects with its own scheme as a one-layer scene with that scheme and as the reference, on both layouts",
                 "[kernels][grid][advection][per_layer]") {
    const GridLayout layout = GENERATE(GridLayout::Collocated, GridLayout::Mac);
    const Backtrace trace = GENERATE(Backtrace::Euler, Backtrace::Rk2);
    INFO("layout " << int(layout) << ", back-trace " << int(trace));
    GridConfig cfg = mixed_config(layout);
    cfg.backtrace = trace;
    const reference::Grid<double> g(cfg);
    const float dt = 0.05f;
    std::mt19937 rng(29);
    // Traces of up to 2.5 cells (walls, obstacles and the schemes' fallbacks), rough fields.
    const double vmax = 2.5 * g.h / double(dt);
    Plane<double> u0 = rounded(random_plane(g, rng, -vmax, vmax)), v0 = rounded(random_plane(g, rng, -vmax, vmax));
    if (layout == GridLayout::Mac) reference::mac_zero_solid_faces(g, u0, v0);
    std::vector<Plane<double>> dye0;
    for (std::size_t l = 0; l < cfg.layers.size(); ++l) dye0.push_back(rounded(random_plane(g, rng, 0.0, 1.0)));
    const std::vector<float> velocity = to_float({&u0, &v0});

    grid::GridFluid mixed(*ctx, cfg, dt, {});
    mixed.upload(grid::FieldId::Velocity, velocity);
    mixed.upload(grid::FieldId::Dye, to_float({&dye0[0], &dye0[1], &dye0[2], &dye0[3]}));
    run([&](gpu::Recorder& rec) { mixed.record_advect(rec, grid::FieldId::Dye); });
    const std::vector<float> dye = mixed.download(grid::FieldId::Dye);
    const auto cells = std::size_t(g.cells());

    for (std::size_t l = 0; l < cfg.layers.size(); ++l) {
        INFO("layer " << cfg.layers[l].name);
        const GridConfig single = one_layer(cfg, l);
        grid::GridFluid alone(*ctx, single, dt, {});
        alone.upload(grid::FieldId::Velocity, velocity);
        alone.upload(grid::FieldId::Dye, to_float({&dye0[l]}));
        run([&](gpu::Recorder& rec) { alone.record_advect(rec, grid::FieldId::Dye); });
        // The same kernel variant on the same inputs: the same bits.
        CHECK(same_bits(dye, l, alone.download(grid::FieldId::Dye), cells));
        // And the layer's scheme in the double reference.
        const reference::AdvectScheme as{single.advection, single.interpolation, trace};
        Plane<double> ref;
        if (layout == GridLayout::Mac)
            reference::mac_advect_scalar(g, ref, dye0[l], u0, v0, double(dt), as);
        else
            reference::advect(g, ref, dye0[l], u0, v0, double(dt), as);
        if (cfg.layers[l].conserve) reference::conserve_total(g, ref, reference::fluid_sum(g, dye0[l]));
        CHECK(max_diff(dye, int(l), ref) < 1e-5);
    }
    // The schemes differ: the sharp layers are not the semi-Lagrangian one.
    Plane<double> sl;
    if (layout == GridLayout::Mac)
        reference::mac_advect_scalar(g, sl, dye0[1], u0, v0, double(dt), reference::AdvectScheme{});
    else
        reference::advect(g, sl, dye0[1], u0, v0, double(dt), reference::AdvectScheme{});
    CHECK(max_diff(dye, 1, sl) > 1e-2);
}

TEST_CASE_METHOD(test::GpuFixture, "whole steps with a scheme per dye layer match the reference GridSolver",
                 "[kernels][grid][advection][per_layer]") {
    const Solver solver = GENERATE(Solver::RedBlackGaussSeidel, Solver::Jacobi);   // compact and full scratch
    INFO("solver " << int(solver));
    GridConfig cfg = mixed_config(GridLayout::Collocated);
    cfg.solver = solver;
    cfg.viscosity = 2e-3f;
    cfg.advection = Advection::MacCormack;          // the velocity's, and the layers' without their own
    cfg.layers[0].advection = Advection::SemiLagrangian;
    cfg.layers[3].interpolation = Interpolation::MonotoneCubic;   // MacCormack cubic
    Emitter e;
    e.position = {0.2f, 0.2f};
    e.radius = 0.05f;
    e.layer = 0;
    e.rate = 4.0f;
    e.force = {6.0f, 2.0f};
    cfg.emitters = {e};
    const Splat splat = test::step_splat(0.0f, 1);
    Splat ink = splat;
    ink.position = {0.6f, 0.75f};
    ink.layer = 2;
    ink.velocity = {2.0f, -1.0f};
    Splat haze = ink;
    haze.position = {0.2f, 0.7f};
    haze.layer = 3;
    cfg.splats = {splat, ink, haze};
    const float dt = 0.05f;
    const reference::Grid<double> g(cfg);
    const auto [ref, dye, vel] = test::step_with_reference(*this, cfg, dt, 10);
    double peak_u = 0;
    for (double x : ref.u) peak_u = std::max(peak_u, std::abs(x));
    REQUIRE(peak_u > 0.1);
    CHECK(max_diff(vel, 0, ref.u) < 2e-4 * std::max(1.0, peak_u));
    CHECK(max_diff(vel, 1, ref.v) < 2e-4 * std::max(1.0, peak_u));
    for (std::size_t l = 0; l < cfg.layers.size(); ++l) {
        INFO("layer " << cfg.layers[l].name);
        REQUIRE(test::fluid_max(g, ref.dye[l]) > 0.1);
        CHECK(max_diff(dye, int(l), ref.dye[l]) < 4e-4);
    }
    // The conserved BFECC layer keeps its splat's total (no diffusion, no source after step 0).
    CHECK(std::abs(reference::fluid_sum(g, plane_of(dye, 1, g.cells())) / reference::fluid_sum(g, ref.dye[1]) - 1) < 1e-4);
}
