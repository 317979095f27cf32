#include "interact/ledger.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slosh::interact {

namespace {

std::string name(FluidKey key) {
    return std::string(key.system == FluidSystem::Particles ? "particle fluid " : "dye layer ") +
           std::to_string(key.index);
}

}  // namespace

Ledger::Ledger(const FluidSetup& fluids, double dye_unit_mass)
    : confirmed_particles_(fluids.lattice_mass.size(), 0.0),
      confirmed_dye_(std::size_t(std::max(0, fluids.dye_layers)), 0.0),
      spout_particles_(confirmed_particles_.size(), 0.0),
      spout_dye_(confirmed_dye_.size(), 0.0),
      dye_unit_mass_(dye_unit_mass) {}

bool Ledger::valid(FluidKey key) const {
    const std::size_t n = key.system == FluidSystem::Particles ? confirmed_particles_.size() : confirmed_dye_.size();
    return key.index >= 0 && std::size_t(key.index) < n;
}

std::vector<FluidKey> Ledger::keys() const {
    std::vector<FluidKey> out;
    for (std::size_t i = 0; i < confirmed_particles_.size(); ++i) out.push_back({FluidSystem::Particles, int(i)});
    for (std::size_t i = 0; i < confirmed_dye_.size(); ++i) out.push_back({FluidSystem::Grid, int(i)});
    return out;
}

double Ledger::weight(FluidKey key) const { return key.system == FluidSystem::Particles ? 1.0 : dye_unit_mass_; }

// One lookup for both constnesses (deducing the const from the ledger, no const_cast).
template <class Self>
auto& Ledger::confirmed_in(Self& self, FluidKey key) {
    if (!self.valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    return key.system == FluidSystem::Particles ? self.confirmed_particles_[std::size_t(key.index)]
                                                : self.confirmed_dye_[std::size_t(key.index)];
}

double& Ledger::confirmed(FluidKey key) { return confirmed_in(*this, key); }

double Ledger::confirmed(FluidKey key) const { return confirmed_in(*this, key); }

double Ledger::sum_for(const std::map<std::pair<std::uint64_t, std::uint64_t>, Pending>& entries, FluidKey key) {
    double sum = 0.0;
    for (const auto& [where, p] : entries)
        if (p.key == key) sum += p.amount;
    return sum;
}

double Ledger::held(FluidKey key) const {
    double releasing = sum_for(releases_, key);
    for (const auto& [request, p] : dye_releases_)
        if (p.key == key) releasing += p.amount;
    return confirmed(key) + sum_for(takes_, key) - releasing;
}

double Ledger::releasable(FluidKey key) const {
    double releasing = sum_for(releases_, key);
    for (const auto& [request, p] : dye_releases_)
        if (p.key == key) releasing += p.amount;
    return std::max(0.0, confirmed(key) - releasing);
}

double Ledger::held_mass() const {
    double sum = 0.0;
    for (FluidKey key : keys()) sum += weight(key) * held(key);
    return sum;
}

double Ledger::capacity_use() const {
    double sum = 0.0;
    for (FluidKey key : keys()) sum += weight(key) * confirmed(key);
    for (const auto& [where, p] : takes_) sum += p.amount;  // particle takes are kg
    for (const auto& [request, a] : dye_absorbs_) sum += dye_unit_mass_ * a.amount;
    return sum;
}

double Ledger::spout_total(FluidKey key) const {
    if (!valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    return key.system == FluidSystem::Particles ? spout_particles_[std::size_t(key.index)]
                                                : spout_dye_[std::size_t(key.index)];
}

void Ledger::add_take(std::uint64_t batch, std::uint32_t id, FluidKey key, double amount) {
    if (!valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    takes_[{batch, id}].key = key;
    takes_[{batch, id}].amount += amount;
}

double Ledger::refund_takes(std::uint32_t id) {
    double refunded = 0.0;
    for (auto it = takes_.begin(); it != takes_.end();) {
        if (it->first.second == id) {
            refunded += it->second.amount;
            it = takes_.erase(it);
        } else {
            ++it;
        }
    }
    return refunded;
}

void Ledger::add_release(std::uint64_t batch, std::size_t index, FluidKey key, double amount) {
    if (!valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    releases_[{batch, index}] = {key, amount};
}

double Ledger::refund_release(std::uint64_t batch, std::size_t index) {
    const auto it = releases_.find({batch, index});
    if (it == releases_.end()) return 0.0;
    const double amount = it->second.amount;
    releases_.erase(it);
    return amount;
}

void Ledger::confirm(std::uint64_t batch) {
    const auto settle = [&](auto& entries, double sign) {
        auto it = entries.lower_bound({batch, 0});
        while (it != entries.end() && it->first.first == batch) {
            confirmed(it->second.key) += sign * it->second.amount;
            it = entries.erase(it);
        }
    };
    settle(takes_, 1.0);
    settle(releases_, -1.0);
}

void Ledger::add_dye_absorb(std::uint64_t request, int layer, double max_amount) {
    const FluidKey key{FluidSystem::Grid, layer};
    if (!valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    dye_absorbs_[request] = {key, max_amount};
}

double Ledger::settle_dye_absorb(std::uint64_t request, double taken) {
    const auto it = dye_absorbs_.find(request);
    const std::string what = "dye absorb request " + std::to_string(request);
    if (it == dye_absorbs_.end()) throw std::invalid_argument(what + " is not pending");
    const double max_amount = it->second.amount;
    if (!(taken >= 0.0) || !(taken <= max_amount))
        throw std::invalid_argument(what + ": " + std::to_string(taken) + " taken, outside [0, " +
                                    std::to_string(max_amount) + "]");
    confirmed(it->second.key) += taken;
    dye_absorbs_.erase(it);
    return max_amount;
}

void Ledger::add_dye_release(std::uint64_t request, int layer, double amount) {
    const FluidKey key{FluidSystem::Grid, layer};
    if (!valid(key)) throw std::invalid_argument("the sponge knows no " + name(key));
    dye_releases_[request] = {key, amount};
}

double Ledger::settle_dye_release(std::uint64_t request, double added) {
    const auto it = dye_releases_.find(request);
    const std::string what = "dye release request " + std::to_string(request);
    if (it == dye_releases_.end()) throw std::invalid_argument(what + " is not pending");
    if (!(added >= 0.0) || !(added <= it->second.amount))
        throw std::invalid_argument(what + ": " + std::to_string(added) + " added, outside [0, " +
                                    std::to_string(it->second.amount) + "]");
    confirmed(it->second.key) -= added;
    dye_releases_.erase(it);
    return added;
}

void Ledger::add_spout(FluidKey key, double amount) {
    confirmed(key) += amount;
    (key.system == FluidSystem::Particles ? spout_particles_ : spout_dye_)[std::size_t(key.index)] += amount;
}

}  // namespace slosh::interact
