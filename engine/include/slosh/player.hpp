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

#include "slosh/player_config.hpp"
#include "slosh/result.hpp"
#include "slosh/scene.hpp"

namespace slosh {

namespace interact {
class PlayerState;
}

// ---- The world the player lives in ---------------------------------------------------------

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
