#include "interact/absorb.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slosh::interact {

// ---- Shadow --------------------------------------------------------------------------------

void Shadow::catch_up(std::uint64_t export_frame) {
    std::erase_if(entries_, [&](const auto& e) { return e.second.applied_at && *e.second.applied_at <= export_frame; });
}

std::optional<float> Shadow::mass_of(const ParticleRow& row) const {
    const auto it = entries_.find(row.id);
    if (it == entries_.end()) return row.mass;
    if (it->second.removed) return std::nullopt;
    return it->second.mass;
}

void Shadow::set_mass(std::uint32_t id, float mass, std::uint64_t batch) {
    entries_[id] = {false, mass, batch, std::nullopt};
}

void Shadow::set_removed(std::uint32_t id, std::uint64_t batch) { entries_[id] = {true, 0.0f, batch, std::nullopt}; }

void Shadow::mark_dead(std::uint32_t id) {
    // Only an id with edits in flight can be rejected; its entry waits for the confirm of its
    // latest batch like any other, after which exports show it gone (or its slot reused).
    const auto it = entries_.find(id);
    if (it != entries_.end()) it->second.removed = true;
}

void Shadow::confirm(std::uint64_t batch, std::uint64_t frame) {
    for (auto& [id, e] : entries_)
        if (e.batch == batch) e.applied_at = frame;
}

// ---- Splitting a frame's absorption --------------------------------------------------------

float float_at_or_above(double x) {
    float f = float(x);
    if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

namespace {

// Keeps `keep` (rounded up to a float) of a particle of mass m.
Take keep_mass(const Candidate& c, double keep) {
    const float kept = float_at_or_above(std::max(keep, 0.0));
    if (kept >= c.mass) return {c.id, c.fluid, 0.0, false, c.mass};
    return {c.id, c.fluid, double(c.mass) - double(kept), false, kept};
}

Take remove_all(const Candidate& c) { return {c.id, c.fluid, double(c.mass), true, 0.0f}; }

}  // namespace

std::vector<Take> split_absorption(std::span<const Candidate> candidates, double budget, double room,
                                   std::span<const double> min_mass) {
    double available = 0.0;
    for (const Candidate& c : candidates) available += double(c.mass);
    const double amount = std::min({budget, room, available});
    if (!(amount > 0.0)) return {};

    // First every particle gives its share, or, where the share would leave less than its
    // minimum, only what keeps it at the minimum.
    std::vector<Take> takes;
    std::vector<std::size_t> too_small;  // indices into takes
    double total = 0.0;
    for (const Candidate& c : candidates) {
        const double m = double(c.mass);
        const double share = amount * (m / available);
        const double floor_mass = min_mass[c.fluid];
        if (m - share < floor_mass) {
            too_small.push_back(takes.size());
            takes.push_back(keep_mass(c, floor_mass));
        } else {
            takes.push_back(keep_mass(c, m - share));
        }
        total += takes.back().amount;
    }
    // Then those left below the minimum go whole, in id order, while the room allows.
    for (std::size_t i : too_small) {
        const Candidate& c = candidates[i];
        const double extra = double(c.mass) - takes[i].amount;
        if (total + extra <= room) {
            takes[i] = remove_all(c);
            total += extra;
        }
    }
    std::erase_if(takes, [](const Take& t) { return t.amount == 0.0 && !t.removed; });
    return takes;
}

}  // namespace slosh::interact
