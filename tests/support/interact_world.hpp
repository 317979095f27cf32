#pragma once
// A CPU stand-in for the engine side of issue 7, for the player's tests: particles by stable id
// (slots reused), a dye grid, an export ring `export_lag` frames deep, imports applied at the
// start of the next frame, answers (confirm, refunds, dye reports) delivered `answer_lag` frames
// after they happen. Particles move in straight lines at their velocity (no forces), so where a
// particle will be is exactly where its exported velocity says.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <ranges>
#include <set>
#include <vector>

#include <glm/geometric.hpp>

#include "slosh/player.hpp"

namespace slosh::test {

// The two-fluid setup the absorb and release tests share: lattice spacing 0.02 m, lattice
// masses 0.4 and 0.8 kg, 60 frames per second.
inline constexpr double kDt = 1.0 / 60.0;
inline constexpr double kS = 0.02;
inline const std::vector<double> kLattice{0.4, 0.8};
inline FluidSetup two_fluids() {
    FluidSetup f;
    f.spacing = kS;
    f.lattice_mass = kLattice;
    return f;
}

struct WorldParticle {
    glm::dvec2 x{0.0}, v{0.0};
    float mass = 0.0f;
    std::uint32_t fluid = 0;
};

class FakeEngine {
public:
    FakeEngine(int export_lag, int answer_lag, glm::dvec2 domain) : export_lag_(export_lag), answer_lag_(answer_lag), domain_(domain) {}

    // ---- the world ----
    std::uint32_t add(const WorldParticle& p) {
        std::uint32_t id;
        if (!free_ids_.empty()) {
            id = *free_ids_.begin();
            free_ids_.erase(free_ids_.begin());
        } else {
            id = next_id_++;
        }
        particles_[id] = p;
        return id;
    }
    void kill(std::uint32_t id) {
        const auto it = particles_.find(id);
        killed_[it->second.fluid] += double(it->second.mass);
        particles_.erase(it);
        free_ids_.insert(id);
    }
    const std::map<std::uint32_t, WorldParticle>& particles() const { return particles_; }
    double world_mass(std::uint32_t fluid) const {
        double sum = 0.0;
        for (const auto& [id, p] : particles_)
            if (p.fluid == fluid) sum += double(p.mass);
        return sum;
    }
    double killed(std::uint32_t fluid) const {
        const auto it = killed_.find(fluid);
        return it == killed_.end() ? 0.0 : it->second;
    }
    std::size_t capacity = 1u << 20;  // additions past it are refused

    // Dye: a grid of nx x ny cells of side `cell` per layer, amounts in dye units per cell.
    void make_grid(int layers, int nx, int ny, double cell) {
        nx_ = nx;
        ny_ = ny;
        cell_ = cell;
        dye_.assign(std::size_t(layers), std::vector<double>(std::size_t(nx * ny), 0.0));
    }
    std::vector<std::vector<double>>& dye() { return dye_; }
    double world_dye(int layer) const {
        double sum = 0.0;
        for (double c : dye_[std::size_t(layer)]) sum += c;
        return sum;
    }

    // ---- the frame loop ----
    std::uint64_t frame() const { return frame_; }

    // The export the player reads this frame: export_lag frames old (the oldest there is early on).
    ExportedParticles latest() const {
        const Snapshot& s = ring_.size() > std::size_t(export_lag_) ? ring_[ring_.size() - 1 - std::size_t(export_lag_)] : ring_.front();
        return {s.frame, s.rows};
    }

    // Snapshot the start state as frame 0's export.
    void start() { snapshot(); }

    void submit(PlayerImports imports) { submitted_.push_back(std::move(imports)); }

    // Frame n+1: apply what was submitted, tell the player (after answer_lag frames), move,
    // snapshot. `before_apply` runs first (a kill zone).
    void advance(Player& player, double dt, const std::function<void(FakeEngine&)>& before_apply = {}) {
        ++frame_;
        if (before_apply) before_apply(*this);
        for (PlayerImports& imports : submitted_) apply(imports);
        submitted_.clear();
        for (WorldParticle& p : particles_ | std::views::values) p.x += p.v * dt;
        snapshot();
        deliver(player, false);
    }

    // Deliver every answer still held back.
    void flush(Player& player) { deliver(player, true); }

    // Checks the engine runs on every addition when it applies it: the smallest distance from a
    // new particle to any other particle present at that moment (new ones included).
    double closest_new_gap = 1e300;
    int rejected_edits = 0;      // edits and removals of particles already dead
    int refused_additions = 0;   // additions past `capacity`

private:
    struct Snapshot {
        std::uint64_t frame;
        std::vector<ParticleRow> rows;
    };
    struct Answer {
        std::uint64_t due;
        std::function<void(Player&)> tell;
    };

    void snapshot() {
        Snapshot s{frame_, {}};
        for (const auto& [id, p] : particles_)
            s.rows.push_back({id, glm::vec2(p.x), glm::vec2(p.v), p.mass, p.fluid});
        ring_.push_back(std::move(s));
        while (ring_.size() > std::size_t(export_lag_) + 1) ring_.pop_front();
    }

    void later(std::function<void(Player&)> tell) { answers_.push_back({frame_ + std::uint64_t(answer_lag_), std::move(tell)}); }

    void deliver(Player& player, bool all) {
        while (!answers_.empty() && (all || answers_.front().due <= frame_)) {
            answers_.front().tell(player);
            answers_.pop_front();
        }
    }

    void apply(const PlayerImports& im) {
        const std::uint64_t batch = im.batch;
        for (const MassEdit& e : im.edits) {
            const auto it = particles_.find(e.id);
            if (it == particles_.end()) {
                ++rejected_edits;
                later([id = e.id](Player& p) { p.refund(id); });
            } else {
                it->second.mass = e.mass;
            }
        }
        for (std::uint32_t id : im.removals) {
            if (!particles_.count(id)) {
                ++rejected_edits;
                later([id](Player& p) { p.refund(id); });
            } else {
                particles_.erase(id);
                free_ids_.insert(id);
            }
        }
        std::vector<glm::dvec2> placed;
        for (std::size_t i = 0; i < im.additions.size(); ++i) {
            const ReleasedParticle& r = im.additions[i];
            if (particles_.size() >= capacity) {
                ++refused_additions;
                later([batch, i](Player& p) { p.refund_release(batch, i); });
                continue;
            }
            const glm::dvec2 x(r.x);
            for (const auto& [id, q] : particles_) closest_new_gap = std::min(closest_new_gap, glm::length(q.x - x));
            add({x, glm::dvec2(r.v), r.mass, r.fluid});
        }
        for (const DyeAbsorbRequest& q : im.dye_absorb) {
            const double taken = take_dye(q);
            later([id = q.id, taken](Player& p) { p.report_dye_absorbed(id, taken); });
        }
        for (const DyeReleaseRequest& q : im.dye_release) {
            const double added = add_dye(q);
            later([id = q.id, added](Player& p) { p.report_dye_released(id, added); });
        }
        later([batch, f = frame_](Player& p) { p.confirm(batch, f); });
    }

    std::vector<std::size_t> cells_in(const Rect& r) const {
        std::vector<std::size_t> out;
        for (int j = 0; j < ny_; ++j)
            for (int i = 0; i < nx_; ++i) {
                const glm::dvec2 c{(i + 0.5) * cell_, (j + 0.5) * cell_};
                if (c.x >= r.min.x && c.x < r.max.x && c.y >= r.min.y && c.y < r.max.y) out.push_back(std::size_t(j * nx_ + i));
            }
        return out;
    }

    // Takes the same fraction of each of the region's cells of the layer, at most max_amount in
    // all; reports the exact double decrease.
    double take_dye(const DyeAbsorbRequest& q) {
        const std::vector<std::size_t> cells = cells_in(q.region);
        std::vector<double>& layer = dye_[std::size_t(q.layer)];
        double total = 0.0;
        for (std::size_t c : cells) total += layer[c];
        if (!(total > 0.0)) return 0.0;
        double fraction = std::min(1.0, q.max_amount / total);
        const auto decrease = [&](bool apply) {
            double taken = 0.0;
            for (std::size_t c : cells) {
                const double now = layer[c] - layer[c] * fraction;
                taken += layer[c] - now;
                if (apply) layer[c] = now;
            }
            return taken;
        };
        // Rounding can put the exact decrease an ulp over the request: shrink until it fits (by
        // halves once the cells' ulps make the small steps stall).
        for (double sum = decrease(false), last = -1.0; sum > q.max_amount; last = sum, sum = decrease(false))
            fraction *= sum == last ? 0.5 : std::min(1.0 - 1e-12, q.max_amount / sum);
        return decrease(true);
    }

    // Spreads the amount over the region's cells; reports what it added (all, or nothing for a
    // region without cells).
    double add_dye(const DyeReleaseRequest& q) {
        const std::vector<std::size_t> cells = cells_in(q.region);
        if (cells.empty()) return 0.0;
        const double each = q.amount / double(cells.size());
        double added = 0.0;
        for (std::size_t k = 0; k + 1 < cells.size(); ++k) {
            dye_[std::size_t(q.layer)][cells[k]] += each;
            added += each;
        }
        dye_[std::size_t(q.layer)][cells.back()] += q.amount - added;
        return q.amount;
    }

    int export_lag_, answer_lag_;
    glm::dvec2 domain_;
    std::uint64_t frame_ = 0;
    std::map<std::uint32_t, WorldParticle> particles_;
    std::set<std::uint32_t> free_ids_;
    std::uint32_t next_id_ = 0;
    std::map<std::uint32_t, double> killed_;
    std::deque<Snapshot> ring_;
    std::vector<PlayerImports> submitted_;
    std::deque<Answer> answers_;
    int nx_ = 0, ny_ = 0;
    double cell_ = 0.0;
    std::vector<std::vector<double>> dye_;
};

}  // namespace slosh::test
