#pragma once
// Live data exchange with a running simulation, for game logic: particle attributes read back
// every frame without stalling the GPU ("export"), and writes applied at the start of the next
// frame ("import"): edits of given particles, additions, removals, impulses, moving obstacles,
// dye and velocity in grid regions (docs/architecture.md "Export and import").
//
// Latency: call Simulation::prepare() (or advance()) and read particle_export(): it holds the
// state at the end of frame n − k, k = frames_in_flight() = 2, where n is the frame the next
// advance() records. Imports queued before that advance() are applied at the start of frame n.
// So game logic sees the fluid k frames late and its writes land k frames after what it saw —
// the price of never waiting for the GPU.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace slosh {

// A particle's stable handle: it names the same particle for the particle's whole life, even
// when the engine moves particles between slots. A removed particle's handle is never valid
// again (a reused index comes with a new generation in the top 8 bits).
using ParticleId = std::uint32_t;
inline constexpr ParticleId kNoParticle = 0xffffffffu;

// What a particle carries, each an exportable column.
enum class Attribute : std::uint8_t {
    Id,            // ParticleId (uint32); always exported
    Position,      // vec2, m
    Velocity,      // vec2, m/s
    Acceleration,  // vec2, m/s², of the last substep
    Mass,          // float, kg/m: the particle's amount of fluid
    Fluid,         // uint32: index into the scene's particles.fluids
    Density,       // float, kg/m²
    Pressure,      // float
};
inline constexpr int kAttributeCount = 8;
// Components of one value of the attribute (1 or 2), each 4 bytes.
int attribute_width(Attribute a);
const char* attribute_name(Attribute a);

// An axis-aligned box in world metres.
struct Box {
    glm::vec2 min{0.0f}, max{0.0f};
    bool contains(glm::vec2 p) const { return p.x >= min.x && p.y >= min.y && p.x <= max.x && p.y <= max.y; }
};

// What to read back each frame. Any set of attributes (the id always comes along); every live
// particle, or only those inside `region`, compacted on the GPU so a large scene does not
// copy every row for a small region of interest.
struct ExportRequest {
    std::vector<Attribute> attributes;
    std::optional<Box> region;
    std::uint32_t max_rows = 0;   // with a region: the most rows kept (0: the capacity)
};

// One frame's exported rows: one column per requested attribute, `rows` values each, in
// ascending id order with a region, else in slot order (free slots skipped).
class ParticleExport {
public:
    int frame = -1;              // the state at the end of this frame
    std::uint32_t rows = 0;
    bool truncated = false;      // more particles matched the region than max_rows

    bool has(Attribute a) const { return present_ & (1u << unsigned(a)); }
    std::span<const ParticleId> ids() const { return column<ParticleId>(Attribute::Id); }
    std::span<const glm::vec2> positions() const { return column<glm::vec2>(Attribute::Position); }
    std::span<const glm::vec2> velocities() const { return column<glm::vec2>(Attribute::Velocity); }
    std::span<const glm::vec2> accelerations() const { return column<glm::vec2>(Attribute::Acceleration); }
    std::span<const float> masses() const { return column<float>(Attribute::Mass); }
    std::span<const std::uint32_t> fluids() const { return column<std::uint32_t>(Attribute::Fluid); }
    std::span<const float> densities() const { return column<float>(Attribute::Density); }
    std::span<const float> pressures() const { return column<float>(Attribute::Pressure); }
    // Bytes of the columns (what crossed from the GPU for this frame, after compaction).
    std::size_t bytes() const;

    // The engine fills these: `rows × attribute_width(a)` 4-byte words per present attribute.
    void set_column(Attribute a, std::vector<std::uint32_t> words);
    void clear();

private:
    template <class T>
    std::span<const T> column(Attribute a) const {
        if (!has(a)) return {};
        return {reinterpret_cast<const T*>(words_[unsigned(a)].data()), rows};
    }
    std::uint32_t present_ = 0;
    std::vector<std::uint32_t> words_[kAttributeCount];
};

// Which attributes an edit sets.
enum EditBits : std::uint32_t {
    kSetPosition = 1u << 0,
    kSetVelocity = 1u << 1,
    kSetMass = 1u << 2,
    kSetFluid = 1u << 3,
    kRemove = 1u << 4,   // the particle is removed (its slot freed once the frame has retired)
};

// A write to one particle, applied at the start of the next frame if the particle still lives
// then (else it is rejected, and reported in particle_rejections()).
struct ParticleEdit {
    ParticleId id = kNoParticle;
    std::uint32_t set = 0;   // EditBits
    glm::vec2 position{0.0f}, velocity{0.0f};
    float mass = 0.0f;
    std::uint32_t fluid = 0;
    // Who asked: rejections go back to the same owner (0: the game, through Simulation; the
    // engine's own clients, such as the player, have their own).
    std::uint32_t owner = 0;
};

// A particle to add at the start of the next frame.
struct ParticleSpawn {
    glm::vec2 position{0.0f}, velocity{0.0f};
    float mass = 0.0f;        // kg/m (> 0)
    std::uint32_t fluid = 0;
};

// Edits the GPU dropped because their particle had died meanwhile (a kill zone, an earlier
// removal), from frames that have retired: callers that keep books (the sponge) refund them.
struct Rejection {
    int frame = 0;
    ParticleEdit edit;
};

// A request to take dye from a grid region, answered when its frame retires.
struct DyeTake {
    std::uint64_t ticket = 0;
    std::uint32_t owner = 0;   // as ParticleEdit::owner
    int frame = 0;          // the frame that took it
    int layer = 0;
    double requested = 0;   // the most it could take
    double taken = 0;       // what the region held, up to `requested`
};

}  // namespace slosh
