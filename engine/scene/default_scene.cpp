// The built-in scene `slosh run` uses without a file (the same as scenes/default.json,
// which a test keeps equal to it).
#include "slosh/scene.hpp"

namespace slosh {

namespace {

Obstacle box(glm::vec2 min, glm::vec2 max) {
    Obstacle o;
    o.shape = Obstacle::Shape::Box;
    o.min = min;
    o.max = max;
    return o;
}

Obstacle circle(glm::vec2 center, float radius) {
    Obstacle o;
    o.shape = Obstacle::Shape::Circle;
    o.center = center;
    o.radius = radius;
    return o;
}

}  // namespace

SceneConfig default_scene() {
    SceneConfig s;
    s.name = "default";
    s.seed = 1;
    s.time = {1.0f / 60.0f, 1, 240};
    s.render.width = 512;
    s.render.height = 512;

    GridConfig& g = s.grid.emplace();
    g.width = 256;
    g.height = 256;  // 1 m x 1 m, h = 1/256 m
    g.viscosity = 1e-5f;
    g.solver = Solver::Jacobi;
    g.diffusion_iterations = 20;
    g.pressure_iterations = 30;
    g.pressure_warm_start = true;   // 30 warm iterations beat 60 cold ones (docs/benchmarks.md)
    g.layers = {
        {"water", {0.10f, 0.45f, 0.95f}, 2e-6f},
        {"oil", {0.95f, 0.45f, 0.05f}, 1e-6f},
        {"honey", {1.00f, 0.80f, 0.20f}, 1e-6f},
        {"ink", {0.85f, 0.15f, 0.70f}, 5e-6f},
    };
    g.obstacles = {
        circle({0.50f, 0.50f}, 0.08f),
        box({0.22f, 0.64f}, {0.38f, 0.68f}),
        box({0.62f, 0.30f}, {0.78f, 0.34f}),
        circle({0.30f, 0.32f}, 0.04f),
    };
    g.emitters = {
        // position, radius, layer, rate, force, start[, stop]
        {{0.05f, 0.40f}, 0.04f, 0, 2.0f, {4.0f, 0.8f}, 0.0f},          // water from the left
        {{0.95f, 0.60f}, 0.04f, 1, 2.0f, {-4.0f, -0.8f}, 0.0f},        // oil from the right
        {{0.55f, 0.05f}, 0.05f, 2, 1.5f, {-0.5f, 3.0f}, 0.0f, 3.0f},   // honey from below, 3 s
        {{0.85f, 0.06f}, 0.03f, 3, 2.5f, {-2.0f, 2.5f}, 1.0f},         // ink from the corner, after 1 s
    };
    g.splats = {
        // time, position, radius, layer, amount, velocity
        {0.5f, {0.50f, 0.85f}, 0.05f, 3, 1.0f, {0.0f, -1.0f}},
        {1.5f, {0.20f, 0.80f}, 0.04f, 0, 1.0f, {1.0f, 0.0f}},
        {2.5f, {0.80f, 0.80f}, 0.04f, 1, 1.0f, {-1.0f, -0.5f}},
    };
    return s;
}

}  // namespace slosh
