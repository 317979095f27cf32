#pragma once
// Absorbing from particles: which exported particles the sponge may drink from, how much each
// gives (docs/player.md "Absorbing", "Latency").
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "slosh/player.hpp"

namespace slosh::interact {

// The player's own edits in flight, per particle id. An export older than an edit's application
// still shows the old mass (or a particle already removed), so until an export at or after the
// application frame arrives, the shadow's value is the truth for that id.
class Shadow {
public:
    // Drops the entries an export of engine frame `export_frame` already reflects.
    void catch_up(std::uint64_t export_frame);
    // The mass to trust for an exported row; nullopt when the particle is gone.
    std::optional<float> mass_of(const ParticleRow& row) const;

    void set_mass(std::uint32_t id, float mass, std::uint64_t batch);
    void set_removed(std::uint32_t id, std::uint64_t batch);
    // The engine rejected an edit: the particle died. Hidden until an export at or after the
    // application of its latest batch arrives.
    void mark_dead(std::uint32_t id);
    // Batch `batch` was applied at the start of engine frame `frame`.
    void confirm(std::uint64_t batch, std::uint64_t frame);

    std::size_t size() const { return entries_.size(); }

private:
    struct Entry {
        bool removed = false;
        float mass = 0.0f;
        std::uint64_t batch = 0;                   // the latest batch that touched it
        std::optional<std::uint64_t> applied_at;   // engine frame that batch applied at
    };
    std::map<std::uint32_t, Entry> entries_;
};

// A particle the sponge overlaps, with the mass to trust.
struct Candidate {
    std::uint32_t id = 0;
    std::uint32_t fluid = 0;
    float mass = 0.0f;
};

struct Take {
    std::uint32_t id = 0;
    std::uint32_t fluid = 0;
    double amount = 0.0;     // exactly double(old mass) - double(new mass)
    bool removed = false;
    float new_mass = 0.0f;   // when kept
};

// Splits min(budget, room, sum of masses) over the candidates in proportion to their mass.
// A particle left below min_mass[fluid] is removed if the whole of it fits in `room`, else it
// keeps exactly (the float at or above) min_mass. Every kept mass is rounded up to a float,
// so the total taken never exceeds the budget, plus the remainders of removed particles, and
// never exceeds `room`. Candidates must be in increasing id order (the order decides who fits).
std::vector<Take> split_absorption(std::span<const Candidate> candidates, double budget, double room,
                                   std::span<const double> min_mass);

// The smallest float >= x (x >= 0).
float float_at_or_above(double x);

}  // namespace slosh::interact
