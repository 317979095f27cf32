#pragma once
// What the sponge holds, per fluid key, and what is still in flight (docs/player.md "Ledger").
//
// Settled amounts are `confirmed`. Amounts in flight stay separate entries until the engine
// confirms or rejects them, so a rejection removes its entry and the sums are exactly what
// they would be had it never been made:
//   held        = confirmed + pending particle takes - pending releases   (what it holds)
//   releasable  = confirmed - pending releases                            (what may leave)
//   capacity use = confirmed + pending particle takes + pending dye absorb maxima (kg)
// Pending releases still count towards capacity (a refused release comes back), pending dye
// absorb requests count at their maximum (the engine may take that much), so capacity holds
// whatever the engine answers.
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "slosh/player.hpp"

namespace slosh::interact {

class Ledger {
public:
    Ledger(const FluidSetup& fluids, double dye_unit_mass);

    bool valid(FluidKey key) const;
    std::vector<FluidKey> keys() const;           // particle fluids first, then dye layers
    double weight(FluidKey key) const;            // kg per unit of the key (1 or dye_unit_mass)

    double held(FluidKey key) const;
    double releasable(FluidKey key) const;        // never below 0
    double held_mass() const;                     // kg
    double capacity_use() const;                  // kg
    double spout_total(FluidKey key) const;

    // Particle edits and removals: `amount` taken from particle `id` by batch `batch`.
    void add_take(std::uint64_t batch, std::uint32_t id, FluidKey key, double amount);
    double refund_takes(std::uint32_t id);        // every pending take from `id`
    // Additions: particle `index` of batch `batch` carries `amount` out.
    void add_release(std::uint64_t batch, std::size_t index, FluidKey key, double amount);
    double refund_release(std::uint64_t batch, std::size_t index);
    // The engine applied `batch`: its pending takes and releases settle.
    void confirm(std::uint64_t batch);

    // Grid dye requests (amounts in dye units).
    void add_dye_absorb(std::uint64_t request, int layer, double max_amount);
    // Throws std::invalid_argument when the report breaks the request; returns its max_amount.
    double settle_dye_absorb(std::uint64_t request, double taken);
    void add_dye_release(std::uint64_t request, int layer, double amount);
    double settle_dye_release(std::uint64_t request, double added);

    // From an unlimited source: settles at once, and is counted apart.
    void add_spout(FluidKey key, double amount);

private:
    struct Pending {
        FluidKey key;
        double amount = 0.0;
    };
    double& confirmed(FluidKey key);
    double confirmed(FluidKey key) const;
    template <class Self>
    static auto& confirmed_in(Self& self, FluidKey key);
    static double sum_for(const std::map<std::pair<std::uint64_t, std::uint64_t>, Pending>& entries, FluidKey key);

    std::vector<double> confirmed_particles_, confirmed_dye_;
    std::vector<double> spout_particles_, spout_dye_;
    double dye_unit_mass_;
    // Keyed {batch, id} for takes and {batch, index} for releases: deterministic order.
    std::map<std::pair<std::uint64_t, std::uint64_t>, Pending> takes_, releases_;
    std::map<std::uint64_t, Pending> dye_absorbs_;   // amount: the request's maximum
    std::map<std::uint64_t, Pending> dye_releases_;
};

}  // namespace slosh::interact
