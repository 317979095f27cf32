#pragma once
// The player: a sponge that walks, jumps, crouches, soaks up fluid and lets it out again
// (the seed thesis §4.1 and §4.3.2; issue 7; docs/player.md).
//
// This is the CPU side of the gameplay, written against plain data: it reads particle rows
// an export hands it (k frames old), and returns the imports the engine applies at the start
// of a later step (particle edits, removals, additions, grid dye requests). Nothing here
// touches the GPU. Amounts are kept in double; particle masses cross the boundary as float,
// and every amount that changes hands is the exact double difference of two floats, so the
// bookkeeping (world + held) is conserved to double rounding.
//
// Units: metres, seconds, kilograms (2D: kg per metre of depth, as the particle masses), and
// "dye units" for grid dye (concentration x m^2, the amount the grid integrates).
#include <compare>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/result.hpp"
#include "slosh/scene.hpp"

namespace slosh {

namespace interact {
class PlayerState;
}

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

// ---- The world the player lives in ---------------------------------------------------------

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

// The solids and the domain, as the scene gives them. The domain [0, w] x [0, h] is a closed
// box (walls, floor, ceiling); obstacles are solid inside.
struct Level {
    glm::dvec2 domain{1.0, 1.0};
    std::vector<Obstacle> solids;
    std::vector<Spout> spouts;
};

// The fluids it can meet. A scene without particles has no particle fluids, without a grid
// no dye layers.
struct FluidSetup {
    double spacing = 0.0;              // particle lattice spacing s, m (> 0 with particle fluids)
    std::vector<double> lattice_mass;  // kg per particle fluid: the mass of a lattice particle
    int dye_layers = 0;                // grid layers
    double cell_size = 0.0;            // grid cell, m (> 0 with dye layers)
};

// The domain (particle domain, else the grid's extent) and every grid and particle obstacle.
Level level_from_scene(const SceneConfig& scene);
// Spacing and lattice masses as the engine's emitters compute them; layers and cell size.
FluidSetup fluid_setup_from_scene(const SceneConfig& scene);

// Cross-checks of a config against a level and its fluids (the box fits the domain, starts
// inside it and free of solids, dye_layers and spouts name fluids that exist).
std::optional<std::string> check(const PlayerConfig& config, const Level& level, const FluidSetup& fluids);

// ---- Particles: what an export gives, what the player asks to import -----------------------

// One exported particle. `id` is the engine's stable handle (a removed id may be reused
// later for a new particle).
struct ParticleRow {
    std::uint32_t id = 0;
    glm::vec2 x{0.0f}, v{0.0f};
    float mass = 0.0f;
    std::uint32_t fluid = 0;
};

// The latest export: the rows of engine frame `frame` (the state after the imports applied at
// that frame's start).
struct ExportedParticles {
    std::uint64_t frame = 0;
    std::span<const ParticleRow> rows;
};

// The radius of a particle's circle: r = r_ref sqrt(m / m_ref), r_ref = s / 2 at the lattice
// mass m_ref of its fluid (2D: area grows with mass). 0 for m <= 0 or non-finite m.
double particle_radius(float mass, double lattice_mass, double spacing);
// Strict overlap of a box and a circle: the closest point of the box is nearer than r to the
// centre. Touching is not overlapping, so a radius 0 never overlaps (not even inside).
bool box_overlaps_circle(const Rect& box, glm::dvec2 centre, double radius);
// The ids of the rows whose circle overlaps `box`, in increasing id order. Rows whose fluid
// is not in `fluids` throw std::invalid_argument.
std::vector<std::uint32_t> overlapped_particles(const Rect& box, std::span<const ParticleRow> rows,
                                                const FluidSetup& fluids);

struct MassEdit {
    std::uint32_t id = 0;
    float mass = 0.0f;  // the new mass
};

struct ReleasedParticle {
    glm::vec2 x{0.0f}, v{0.0f};
    float mass = 0.0f;
    std::uint32_t fluid = 0;
};

// "Take up to max_amount dye units of `layer` from the cells of `region`"; answered by
// Player::report_dye_absorbed with the amount taken (<= max_amount). One per soaked layer a
// frame; together they ask for at most what the rate and the room allow.
struct DyeAbsorbRequest {
    std::uint64_t id = 0;
    Rect region;
    int layer = 0;
    double max_amount = 0.0;
};

// "Add `amount` dye units of `layer` spread over the cells of `region`"; answered by
// Player::report_dye_released with the amount actually added (<= amount; the rest is refunded).
struct DyeReleaseRequest {
    std::uint64_t id = 0;
    Rect region;
    int layer = 0;
    double amount = 0.0;
};

// Everything one player step asks the engine to do, applied at the start of a later step.
// `batch` names it in Player::confirm and Player::refund_release.
struct PlayerImports {
    std::uint64_t batch = 0;
    std::vector<MassEdit> edits;
    std::vector<std::uint32_t> removals;
    std::vector<ReleasedParticle> additions;
    std::vector<DyeAbsorbRequest> dye_absorb;
    std::vector<DyeReleaseRequest> dye_release;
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

// The inputs of the frame at time t of a run with step dt: a key at time tk belongs to the first
// frame whose time is >= tk (within 1e-6 dt); holds come from the keys up to that frame, jump is
// pressed only in the frame a jump key belongs to. Everything starts released, move 0.
PlayerInputs inputs_at(const InputTimeline& timeline, double t, double dt);

// A timeline from JSON text: {"inputs": [{"t": 0, "move": 1}, {"t": 0.5, "jump": true}, ...]}.
// Errors read "<source>: inputs[3].move: 1.5 is out of range; allowed: a number in [-1, 1]".
Result<InputTimeline> parse_input_timeline(std::string_view json_text, std::string_view source);
Result<InputTimeline> load_input_timeline(const std::filesystem::path& path);

// ---- What a frame did (the CSV beside the frames) ------------------------------------------

struct PlayerRecord {
    std::uint64_t frame = 0;
    double time = 0.0;             // s, at the end of the step
    glm::dvec2 position{0.0};      // m, centre of the feet
    glm::dvec2 velocity{0.0};      // m/s
    bool grounded = false, crouching = false;
    std::vector<double> held_particles;  // kg per particle fluid
    std::vector<double> held_dye;        // dye units per layer
    double fullness = 0.0, mass = 0.0, wetness = 0.0;
    double absorbed_particles = 0.0;  // kg taken from particles by this frame's edits and removals
    double released_particles = 0.0;  // kg in this frame's new particles
    double refunded_particles = 0.0;  // kg given back since the previous frame (rejected imports)
    double absorbed_dye = 0.0;        // dye units the engine reported taken since the previous frame
    double released_dye = 0.0;        // dye units the engine reported added since the previous frame
    double spout = 0.0;               // kg from spouts this frame
};

// The header row for `particle_fluids` and `dye_layers` columns of held amounts.
std::string player_csv_header(int particle_fluids, int dye_layers);
// One row (ends in '\n'): numbers in the shortest form that reads back exactly, '.' decimal
// point whatever the locale, booleans 0/1.
std::string player_csv_row(const PlayerRecord& record);
// Header and rows; every record must have the header's column counts (std::invalid_argument).
void write_player_csv(std::ostream& out, int particle_fluids, int dye_layers,
                      std::span<const PlayerRecord> records);

// ---- In a scene ----------------------------------------------------------------------------

// The scene's "player" section (docs/scenes.md): the sponge's settings, its input timeline (a
// headless run's "controller"; `slosh run --inputs FILE` replaces it) and the spouts, whose
// triggers fill it from an unlimited source (the fountain itself is an ordinary hose).
struct PlayerScene {
    PlayerConfig config;
    InputTimeline inputs;
    std::vector<Spout> spouts;
};

// ---- The player ----------------------------------------------------------------------------

// One sponge. Each frame: step() with the inputs, dt and the latest export; hand the returned
// imports to the engine; when the engine applies batch b at the start of engine frame e, call
// refund(id) for each edit or removal it rejected (the particle had died), refund_release(b, i)
// for each addition it refused, then confirm(b, e). Report dye requests when they are done.
// Until confirm, an id's latest edit shadows the stale exported mass (docs/player.md).
class Player {
public:
    // Throws std::invalid_argument with check()'s message when the config does not fit.
    Player(PlayerConfig config, Level level, FluidSetup fluids);
    ~Player();
    Player(Player&&) noexcept;
    Player& operator=(Player&&) noexcept;

    PlayerImports step(const PlayerInputs& inputs, double dt, const ExportedParticles& latest);

    void confirm(std::uint64_t batch, std::uint64_t applied_frame);
    // Puts back exactly what unconfirmed edits and removals took from `id`; returns that amount.
    double refund(std::uint32_t id);
    // Puts back exactly the mass of addition `index` of `batch`; returns it.
    double refund_release(std::uint64_t batch, std::size_t index);
    // `taken` dye units, in [0, max_amount] of the request.
    void report_dye_absorbed(std::uint64_t request, double taken);
    // `added` <= the requested amount; the rest goes back to the sponge.
    void report_dye_released(std::uint64_t request, double added);

    const PlayerConfig& config() const;
    Rect box() const;                      // the body's box now
    glm::dvec2 position() const;           // centre of the feet
    glm::dvec2 velocity() const;
    bool grounded() const;
    bool crouching() const;
    double held(FluidKey key) const;       // best estimate (pending edits counted)
    double held_mass() const;              // kg, dye by dye_unit_mass
    double fullness() const;               // held_mass / capacity, [0, 1]
    double mass() const;                   // dry_mass + held_mass
    double wetness() const;                // wetness_curve(fullness)
    double spout_total(FluidKey key) const;  // everything spouts have given, for conservation
    const PlayerRecord& last_record() const;

private:
    std::unique_ptr<interact::PlayerState> state_;
};

}  // namespace slosh
