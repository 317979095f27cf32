#include "interact/release.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "interact/geometry.hpp"

namespace slosh::interact {

namespace {

// A new particle's centre sits this many spacings below the box: its circle (radius s/2 at
// the lattice mass) clears the box by 0.01 s, so it is not soaked straight back up.
constexpr double kRowDepth = 0.51;

}  // namespace

std::vector<glm::dvec2> release_slots(const Rect& box, double s) {
    std::vector<glm::dvec2> slots;
    const double width = box.max.x - box.min.x;
    const int across = std::max(1, int(std::floor(width / s + 1e-9)));
    const double centre = 0.5 * (box.min.x + box.max.x);
    const double row_y = box.min.y - kRowDepth * s;
    for (int i = 0; i < across; ++i) slots.push_back({centre + (double(i) - 0.5 * double(across - 1)) * s, row_y});
    const double height = box.max.y - box.min.y;
    const int up = std::min(2, std::max(1, int(std::floor(height / s + 1e-9))));
    for (int j = 0; j < up; ++j) {
        const double y = box.min.y + (double(j) + 0.5) * s;
        slots.push_back({box.min.x - kRowDepth * s, y});
        slots.push_back({box.max.x + kRowDepth * s, y});
    }
    return slots;
}

Releaser::Releaser(const PlayerConfig& config, const Level& level, const FluidSetup& fluids)
    : config_(config), level_(level), fluids_(fluids), owed_(fluids.lattice_mass.size(), 0.0) {}

void Releaser::owe(std::uint32_t fluid, double amount, double frame_share) {
    owed_[fluid] = std::min(owed_[fluid] + amount, frame_share + fluids_.lattice_mass[fluid]);
}

void Releaser::forgive() { std::fill(owed_.begin(), owed_.end(), 0.0); }

std::vector<KnownParticle> Releaser::nearby(const Rect& box, const ExportedParticles& latest, double age) const {
    // Anything that could come within the gap of a slot: the slots lie within one spacing of the box.
    const double s = fluids_.spacing;
    const double reach = (1.0 + config_.release_min_gap) * s;
    const Rect zone{box.min - reach, box.max + reach};
    std::vector<KnownParticle> out;
    for (const ParticleRow& row : latest.rows) {
        const glm::dvec2 seen(row.x);
        const glm::dvec2 now = seen + glm::dvec2(row.v) * age;
        const Rect path{glm::min(seen, now), glm::max(seen, now)};
        if (boxes_overlap(path, zone) || contains(zone, path)) out.push_back({seen, now});
    }
    return out;
}

bool Releaser::slot_free(glm::dvec2 p, std::span<const KnownParticle> known, std::span<const ReleasedParticle> placed,
                         std::uint64_t frame, double dt) const {
    const double s = fluids_.spacing;
    if (circle_blocked(p, 0.5 * s, level_)) return false;
    const double gap = config_.release_min_gap * s;
    for (const KnownParticle& k : known)
        if (distance_to_segment(p, k.seen, k.now) < gap) return false;
    for (const Recent& r : recent_) {
        const glm::dvec2 now = r.x + r.v * (double(frame - r.frame) * dt);
        if (distance_to_segment(p, r.x, now) < gap) return false;
    }
    for (const ReleasedParticle& q : placed)
        if (glm::length(p - glm::dvec2(q.x)) < gap) return false;
    return true;
}

int Releaser::most_owed(std::span<const double> left) const {
    int best = -1;
    double best_ratio = 1.0;
    for (std::size_t f = 0; f < owed_.size(); ++f) {
        const double m = double(float(fluids_.lattice_mass[f]));
        if (owed_[f] < m || left[f] < m) continue;
        const double ratio = owed_[f] / m;
        if (ratio >= best_ratio && (best < 0 || ratio > best_ratio)) {
            best = int(f);
            best_ratio = ratio;
        }
    }
    return best;
}

std::vector<ReleasedParticle> Releaser::emit(const Rect& box, glm::dvec2 velocity, std::span<const double> releasable,
                                             std::span<const KnownParticle> known, std::uint64_t frame, double dt) {
    std::vector<double> left(releasable.begin(), releasable.end());
    std::vector<ReleasedParticle> placed;
    const glm::vec2 v(velocity + glm::dvec2(0.0, -config_.release_speed));
    for (const glm::dvec2 slot : release_slots(box, fluids_.spacing)) {
        const int f = most_owed(left);
        if (f < 0) break;
        const glm::dvec2 x = glm::dvec2(glm::vec2(slot));  // where the float position really is
        if (!slot_free(x, known, placed, frame, dt)) continue;
        const float m = float(fluids_.lattice_mass[std::size_t(f)]);
        placed.push_back({glm::vec2(slot), v, m, std::uint32_t(f)});
        owed_[std::size_t(f)] -= double(m);
        left[std::size_t(f)] -= double(m);
    }
    for (const ReleasedParticle& p : placed) recent_.push_back({glm::dvec2(p.x), glm::dvec2(p.v), frame});
    return placed;
}

void Releaser::forget_before(std::uint64_t frame, std::uint64_t frames) {
    while (!recent_.empty() && recent_.front().frame + frames < frame) recent_.pop_front();
}

}  // namespace slosh::interact
