// The MAC layout against analytic answers: the projection of a flow plus a gradient returns
// the flow at second order in h, and its whole step keeps the
// compact divergence at the solver's floor.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "support/analytic.hpp"
#include "support/gpu_fixture.hpp"
#include "support/grid.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"

using namespace slosh;
using reference::Plane;
using analytic::sample_faces;
using test::plane_of;
using test::to_float;

namespace {

// Relative L2 over the fluid faces.
double face_error(const reference::Grid<double>& g, const std::vector<float>& vel, const Plane<double>& u,
                  const Plane<double>& v) {
    const auto n = std::size_t(g.cells());
    double num = 0, den = 0;
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!reference::mac_face_solid(g, 0, i, j)) {
                num += std::pow(double(vel[c]) - u[c], 2);
                den += u[c] * u[c];
            }
            if (!reference::mac_face_solid(g, 1, i, j)) {
                num += std::pow(double(vel[n + c]) - v[c], 2);
                den += v[c] * v[c];
            }
        }
    return std::sqrt(num / den);
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "mac projection of a flow plus a gradient converges at second order as h halves",
                 "[physics][grid][mac]") {
    // u = curl psi + grad phi on the unit box, psi = 100 s(x) s(y), phi = 100 s(x) s(y) with
    // s(t) = t^2 (1 - t)^2: neither part has normal flow on the walls, so the exact projection is
    // curl psi. Multigrid to the float floor: what is left is the discretisation's error, O(h^2)
    // for the MAC divergence and gradient. (Taylor-Green plus cos(pi x) cos(pi y) would not do:
    // both are eigenfunctions of the discrete operators and project exactly, to 4e-6.)
    auto s = [](double t) { return t * t * (1 - t) * (1 - t); };
    auto ds = [](double t) { return 2 * t * (1 - t) * (1 - 2 * t); };
    auto curl_u = [&](glm::dvec2 p) { return 100 * s(p.x) * ds(p.y); };
    auto curl_v = [&](glm::dvec2 p) { return -100 * ds(p.x) * s(p.y); };
    auto grad_u = [&](glm::dvec2 p) { return 100 * ds(p.x) * s(p.y); };
    auto grad_v = [&](glm::dvec2 p) { return 100 * s(p.x) * ds(p.y); };
    double previous = 0;
    for (int n : {16, 32, 64}) {
        GridConfig cfg;
        cfg.layout = GridLayout::Mac;
        cfg.width = cfg.height = n;
        cfg.solver = Solver::Multigrid;
        cfg.pressure_iterations = 14;
        cfg.pressure_warm_start = false;
        cfg.emitters = {test::dormant_force()};
        const reference::Grid<double> g(cfg);
        auto [u0, v0] = sample_faces(g, [&](glm::dvec2 p) { return curl_u(p) + grad_u(p); },
                                     [&](glm::dvec2 p) { return curl_v(p) + grad_v(p); });
        const auto [ue, ve] = sample_faces(g, curl_u, curl_v);
        grid::GridFluid fluid(*ctx, cfg, 0.01f, {});
        fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
        run([&](gpu::Recorder& rec) { fluid.record_project(rec, 0); });
        const double e = face_error(g, fluid.download(grid::FieldId::Velocity), ue, ve);
        INFO("n " << n << ": relative L2 " << e);
        CHECK(e < 0.05);
        if (previous > 0) {
            const double order = std::log2(previous / e);
            INFO("order " << order);
            CHECK(order > 1.8);
        }
        previous = e;
    }
}

TEST_CASE_METHOD(test::GpuFixture, "mac steps keep the compact divergence at the solver's residual round an obstacle",
                 "[physics][grid][mac]") {
    // A swirl pushed past a box for 20 steps with the defaults' schemes and multigrid: every step
    // ends in a projection, so the faces' compact divergence is the last solve's residual.
    GridConfig cfg;
    cfg.layout = GridLayout::Mac;
    cfg.width = cfg.height = 32;
    cfg.solver = Solver::Multigrid;
    cfg.pressure_iterations = 10;
    cfg.viscosity = 1e-3f;
    Obstacle box;
    box.min = {0.55f, 0.40f};
    box.max = {0.70f, 0.62f};
    cfg.obstacles = {box};
    Emitter e;
    e.position = {0.25f, 0.5f};
    e.radius = 0.08f;
    e.force = {8.0f, 3.0f};
    e.layer = 0;
    e.rate = 1.0f;
    cfg.emitters = {e};
    cfg.layers = {{"dye", {1, 1, 1}, 0.0f}};
    const float dt = 1.0f / 60;
    grid::GridFluid fluid(*ctx, cfg, dt, {});
    run([&](gpu::Recorder& rec) {
        for (int k = 0; k < 20; ++k) fluid.record_step(rec, k * double(dt), k);
    });
    const reference::Grid<double> g(cfg);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const Plane<double> u = plane_of(vel, 0, g.cells()), v = plane_of(vel, 1, g.cells());
    Plane<double> div;
    reference::mac_divergence(g, u, v, div);
    double peak = 0, worst = 0;
    for (double x : u) peak = std::max(peak, std::abs(x));
    for (double x : v) peak = std::max(peak, std::abs(x));
    for (double x : div) worst = std::max(worst, std::abs(x));
    REQUIRE(peak > 0.3);
    INFO("max |div| h / max |u| = " << worst * g.h / peak);
    CHECK(worst * g.h / peak < 1e-5);
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    CHECK(std::all_of(dye.begin(), dye.end(), [](float x) { return std::isfinite(x) && x >= -1e-6f; }));
}
