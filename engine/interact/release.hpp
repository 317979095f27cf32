#pragma once
// Releasing into particles: whole lattice-mass particles on a lattice row under the sponge,
// never near a known particle (docs/player.md "Releasing").
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/player.hpp"

namespace slosh::interact {

// Where a released particle could go, best first: the lattice row just under the box (centred,
// spacing s), then, for a sponge standing on something, the lowest lattice spots beside its feet.
std::vector<glm::dvec2> release_slots(const Rect& box, double spacing);

// What is known about the particles near the sponge: each one somewhere on the path from where
// it was last seen to where it would be now at its seen velocity.
struct KnownParticle {
    glm::dvec2 seen{0.0};
    glm::dvec2 now{0.0};
};

class Releaser {
public:
    Releaser(const PlayerConfig& config, const Level& level, const FluidSetup& fluids);

    // Fluid `fluid` is owed `amount` kg more this frame; the debt never exceeds what a frame
    // could release plus one particle, so a blocked release does not burst later.
    void owe(std::uint32_t fluid, double amount, double frame_share);
    void forgive();  // the release input was let go: fractions start again at the next press

    // New particles for this frame: fluids that are owed at least a particle's mass and hold
    // it (`releasable`, kg per fluid), placed on free slots, the most-owed fluid first.
    std::vector<ReleasedParticle> emit(const Rect& box, glm::dvec2 velocity, std::span<const double> releasable,
                                       std::span<const KnownParticle> known, std::uint64_t frame, double dt);

    // The export's particles near a release under `box`, seen `age` seconds ago.
    std::vector<KnownParticle> nearby(const Rect& box, const ExportedParticles& latest, double age) const;

    // Forget releases older than `frames` frames (the caller keeps it above the export's lag).
    void forget_before(std::uint64_t frame, std::uint64_t frames);

    double owed(std::uint32_t fluid) const { return owed_[fluid]; }

private:
    struct Recent {
        glm::dvec2 x{0.0}, v{0.0};
        std::uint64_t frame = 0;
    };
    bool slot_free(glm::dvec2 p, std::span<const KnownParticle> known, std::span<const ReleasedParticle> placed,
                   std::uint64_t frame, double dt) const;
    int most_owed(std::span<const double> left) const;

    const PlayerConfig& config_;
    const Level& level_;
    const FluidSetup& fluids_;
    std::vector<double> owed_;
    std::deque<Recent> recent_;
};

}  // namespace slosh::interact
