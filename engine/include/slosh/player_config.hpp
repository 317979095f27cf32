#pragma once
// The player's settings as a scene holds them (the "player" key, docs/scenes.md and
// docs/player.md): the sponge's configuration, its input timeline and its spouts. Kept apart
// from slosh/player.hpp (the gameplay library) so that slosh/scene.hpp can hold a player.
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace slosh {

// ---- Plain geometry ------------------------------------------------------------------------

// An axis-aligned box, world units (m). Empty when max <= min on an axis.
struct Rect {
    glm::dvec2 min{0.0}, max{0.0};
    glm::dvec2 size() const { return max - min; }
    bool empty() const { return !(max.x > min.x && max.y > min.y); }
};

// ---- Configuration -------------------------------------------------------------------------

// A piecewise-linear curve of fullness: factor(f) interpolates between the points, and holds
// the first (last) point's factor before (after) it. Points: 1 to 32, fullness strictly
// increasing, each in [0, 1]; factors in the range the curve's key documents.
struct CurvePoint {
    double fullness = 0.0;
    double factor = 1.0;
};
using Curve = std::vector<CurvePoint>;
double evaluate(const Curve& curve, double fullness);

// The player's own settings. The scene key is "player"; each field's key is its name.
// Every range is checked by check() below.
struct PlayerConfig {
    // --- the body (standing box, side view, y up) ---
    double width = 0.10;           // m, (0, 10]
    double height = 0.12;          // m, (0, 10]
    double crouch_height = 0.07;   // m, (0, height]: the crouched box keeps its feet
    glm::dvec2 start{0.25, 0.0};   // m: the centre of its feet at t = 0 (inside the level, free)
    double gravity = 9.81;         // m/s^2 downwards, [0, 100]
    double max_walk_speed = 1.0;   // m/s, [0, 20]
    double walk_acceleration = 8.0;  // m/s^2 the legs can give, [0, 1000]
    double ground_friction = 1.0;  // Coulomb coefficient mu, [0, 10]: ground acceleration is
                                   // min(walk_acceleration, mu * friction_curve(f) * gravity)
    double air_control = 0.35;     // fraction of walk_acceleration in the air, [0, 1]
    double crouch_speed = 0.5;     // fraction of max_walk_speed while crouched, [0, 1]
    double jump_velocity = 2.2;    // m/s upwards when dry, [0, 20] (apex v^2 / 2g)
    double max_fall_speed = 6.0;   // m/s, (0, 50]
    double max_slope_deg = 50.0;   // a contact whose normal is within this of up is ground, [0, 89]

    // --- fullness effects (f = held mass / capacity in [0, 1]) ---
    Curve jump_curve{{0.0, 1.0}, {1.0, 0.55}};      // x jump_velocity; factors [0, 10], non-increasing
    Curve friction_curve{{0.0, 1.0}, {1.0, 0.3}};   // x ground_friction; factors [0, 10], non-increasing
    Curve wetness_curve{{0.0, 0.0}, {1.0, 1.0}};    // rendering wetness; factors [0, 1], non-decreasing

    // --- the sponge ---
    double capacity = 6.0;         // kg it can hold (all fluids, dye by dye_unit_mass), (0, 1e9]
    double dry_mass = 1.0;         // kg, (0, 1e9]
    double absorb_rate = 3.0;      // kg/s at most, [0, 1e9]
    double release_rate = 2.0;     // kg/s at most, [0, 1e9]
    double min_mass_fraction = 0.2;  // a particle left below this fraction of its fluid's lattice
                                     // mass is removed, (0, 1)
    double release_speed = 0.3;    // m/s downwards added to the sponge's velocity, [0, 10]
    double release_min_gap = 0.9;  // new particles keep this many lattice spacings from every
                                   // known particle, [0.5, 1]
    int release_memory_frames = 8;  // frames a released particle is remembered, [1, 600]
    double dye_unit_mass = 1.0;    // kg one dye unit counts as (capacity and mass), (0, 1e9]
    std::vector<int> dye_layers;   // grid layers it soaks up; empty = all; each in [0, layers)
};

// A range check of every field: std::nullopt when valid, else one sentence
// "player.<key>: <value> is out of range; allowed: <range>".
std::optional<std::string> check(const PlayerConfig& config);

// What is held is keyed by system and index: particle fluids and grid dye layers are separate
// namespaces (particle fluid 0 and dye layer 0 are different things).
enum class FluidSystem : std::uint8_t { Particles = 0, Grid = 1 };
struct FluidKey {
    FluidSystem system = FluidSystem::Particles;
    int index = 0;
    auto operator<=>(const FluidKey&) const = default;
};

// A fountain's trigger: while the sponge overlaps `trigger` and absorbs, it fills at
// absorb_rate with `fluid` from an unlimited source (counted apart: spout_total).
struct Spout {
    Rect trigger;
    FluidKey fluid;
};

// ---- Inputs --------------------------------------------------------------------------------

struct PlayerInputs {
    double move = 0.0;    // [-1, 1]: left to right
    bool jump = false;    // an edge: pressed this frame
    bool crouch = false;
    bool absorb = false;
    bool release = false;  // release wins when both are held
};

// One keyframe at time t (s). A key that sets move/crouch/absorb/release holds that value
// until a later key sets it again; jump = true presses jump once, at that keyframe.
struct InputKey {
    double t = 0.0;
    std::optional<double> move;
    std::optional<bool> crouch, absorb, release;
    bool jump = false;
};

struct InputTimeline {
    std::vector<InputKey> keys;  // t non-decreasing
};

// ---- In a scene ----------------------------------------------------------------------------

// The scene's "player" section (docs/scenes.md): the sponge's settings, its input timeline (a
// headless run's "controller"; `slosh run --inputs FILE` replaces it) and the spouts, whose
// triggers fill it from an unlimited source (the fountain itself is an ordinary hose).
struct PlayerScene {
    PlayerConfig config;
    InputTimeline inputs;
    std::vector<Spout> spouts;
};

}  // namespace slosh
