#pragma once
// The scene: what a simulation contains, parsed from JSON (docs/scenes.md).
// A system the scene does not name (std::nullopt) is never allocated or run.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "slosh/result.hpp"

namespace slosh {

inline constexpr int kMaxDyeLayers = 8;
inline constexpr int kMaxGridSide = 8192;   // device-independent cap; the device may allow less

enum class Solver { Jacobi, RedBlackGaussSeidel };

struct DyeLayer {
    std::string name;
    glm::vec3 color{1.0f};      // linear RGB in [0,1]
    float diffusion = 0.0f;     // m^2/s, >= 0; 0 records no diffusion work for this layer
};

struct Obstacle {
    enum class Shape { Box, Circle };
    Shape shape = Shape::Box;
    glm::vec2 min{0.0f}, max{0.0f};   // Box, world units
    glm::vec2 center{0.0f};           // Circle
    float radius = 0.0f;              // Circle
};

// Continuous source: adds dye (rate, units/s at its centre) and force
// (acceleration, m/s^2 at its centre) with a Gaussian falloff exp(-d^2/r^2),
// while start <= t < stop.
struct Emitter {
    glm::vec2 position{0.0f};
    float radius = 0.0f;
    int layer = -1;             // index into GridConfig::layers, -1 = no dye
    float rate = 0.0f;
    glm::vec2 force{0.0f};
    float start = 0.0f;
    float stop = std::numeric_limits<float>::infinity();
};

// One-shot source applied on the first step with t >= time: adds `amount`
// of dye and `velocity` at its centre, Gaussian falloff exp(-d^2/r^2).
struct Splat {
    float time = 0.0f;
    glm::vec2 position{0.0f};
    float radius = 0.0f;
    int layer = -1;
    float amount = 0.0f;
    glm::vec2 velocity{0.0f};
};

struct GridConfig {
    int width = 128, height = 128;  // interior cells
    float cell_size = 0.0f;         // m; 0 means 1/height (domain is 1 m tall)
    float viscosity = 0.0f;         // m^2/s, >= 0
    Solver solver = Solver::Jacobi;
    int diffusion_iterations = 20;
    int pressure_iterations = 40;
    std::vector<DyeLayer> layers;
    std::vector<Obstacle> obstacles;
    std::vector<Emitter> emitters;
    std::vector<Splat> splats;

    float h() const { return cell_size > 0.0f ? cell_size : 1.0f / float(height); }
    // True when something can make the velocity non-zero. When false the
    // velocity step and dye advection are skipped and their memory never allocated.
    bool has_velocity() const;
};

struct TimeConfig {
    float dt = 1.0f / 60.0f;    // s per step
    int steps_per_frame = 1;
    int frames = 120;           // default for `slosh run` without --frames
};

struct RenderConfig {
    int width = 512, height = 512;        // output pixels
    glm::vec3 background{0.06f, 0.07f, 0.10f};      // sRGB, like every colour in a scene
    glm::vec3 obstacle_color{0.32f, 0.34f, 0.38f};
    float exposure = 1.0f;                // opacity per unit dye
};

struct SceneConfig {
    std::string name = "scene";
    std::uint64_t seed = 1;
    std::optional<GridConfig> grid;
    TimeConfig time;
    RenderConfig render;
};

// Parse and validate a scene. `source` names the file in error messages.
// Errors read "<source>: <key.path>: <what is wrong>; allowed: <range>".
Result<SceneConfig> parse_scene(std::string_view json_text, std::string_view source);
Result<SceneConfig> load_scene(const std::filesystem::path& path);

// The built-in scene `slosh run` uses without a file: several coloured
// fluids swirling around obstacles.
SceneConfig default_scene();

}  // namespace slosh
