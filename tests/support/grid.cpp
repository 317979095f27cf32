#include "support/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "grid/grid_fluid.hpp"
#include "support/analytic.hpp"
#include "support/gpu_fixture.hpp"

namespace slosh::test {

Plane<double> random_plane(const reference::Grid<double>& g, std::mt19937& rng, double lo, double hi) {
    std::uniform_real_distribution<double> d(lo, hi);
    return analytic::sample(g, [&](glm::dvec2) { return d(rng); });
}

std::vector<float> to_float(std::initializer_list<const Plane<double>*> planes) {
    std::vector<float> out;
    for (const Plane<double>* p : planes)
        for (double v : *p) out.push_back(float(v));
    return out;
}

Plane<double> plane_of(const std::vector<float>& field, int plane, int cells) {
    const auto n = std::size_t(cells);
    return Plane<double>(field.begin() + std::ptrdiff_t(std::size_t(plane) * n),
                         field.begin() + std::ptrdiff_t(std::size_t(plane + 1) * n));
}

double max_diff(const std::vector<float>& gpu, int plane, const Plane<double>& ref) {
    double worst = 0;
    const std::size_t n = ref.size();
    for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(double(gpu[std::size_t(plane) * n + k]) - ref[k]));
    return worst;
}

double fluid_min(const reference::Grid<double>& g, const Plane<double>& x) {
    double m = INFINITY;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) m = std::min(m, x[std::size_t(c)]);
    return m;
}

double fluid_max(const reference::Grid<double>& g, const Plane<double>& x) {
    double m = -INFINITY;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) m = std::max(m, x[std::size_t(c)]);
    return m;
}

double max_solid_abs(const reference::Grid<double>& g, const Plane<double>& x) {
    double m = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (g.solid[std::size_t(c)]) m = std::max(m, std::abs(x[std::size_t(c)]));
    return m;
}

double fluid_max_abs(const reference::Grid<double>& g, const Plane<double>& x) {
    double m = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) m = std::max(m, std::abs(x[std::size_t(c)]));
    return m;
}

std::vector<Obstacle> box_and_circle() {
    Obstacle box;
    box.min = {0.30f, 0.30f};
    box.max = {0.45f, 0.55f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.85f, 0.6f};
    circle.radius = 0.12f;
    return {box, circle};
}

Emitter dormant_force() {
    Emitter e;
    e.position = {0.5f, 0.5f};
    e.radius = 0.01f;
    e.force = {1.0f, 0.0f};
    e.start = 1e6f;
    return e;
}

Emitter push_force(glm::vec2 position) {
    Emitter e;
    e.position = position;
    e.radius = 0.08f;
    e.force = {4.0f, 1.0f};
    return e;
}

SceneConfig smoke_scene(std::string name, GridConfig grid, glm::vec2 push) {
    SceneConfig scene;
    scene.name = std::move(name);
    scene.time.dt = 0.02f;
    GridConfig& cfg = scene.grid.emplace(std::move(grid));
    cfg.layers = {{"smoke", {0.8f, 0.8f, 0.8f}, 0.0f}};
    cfg.emitters = {push_force(push)};
    return scene;
}

Splat step_splat(float time, int layer) {
    Splat splat;
    splat.time = time;
    splat.position = {0.7f, 0.3f};
    splat.radius = 0.08f;
    splat.layer = layer;
    splat.amount = 2.0f;
    splat.velocity = {-3.0f, 1.5f};
    return splat;
}

WholeSteps step_with_reference(GpuFixture& fixture, const GridConfig& cfg, float dt, int steps) {
    grid::GridFluid fluid(*fixture.ctx, cfg, dt, {});
    WholeSteps out{reference::GridSolver<double>(cfg, double(dt)), {}, {}};
    fixture.run([&](gpu::Recorder& rec) {
        for (int k = 0; k < steps; ++k) fluid.record_step(rec, double(k) * double(dt), k);
    });
    for (int k = 0; k < steps; ++k) out.ref.step();
    out.dye = fluid.download(grid::FieldId::Dye);
    out.vel = fluid.download(grid::FieldId::Velocity);
    return out;
}

}  // namespace slosh::test
