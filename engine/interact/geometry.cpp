#include "interact/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "geometry/distance.hpp"

namespace slosh {

double particle_radius(float mass, double lattice_mass, double spacing) {
    const double m = double(mass);
    if (!(m > 0.0) || !std::isfinite(m) || !(lattice_mass > 0.0)) return 0.0;
    return 0.5 * spacing * std::sqrt(m / lattice_mass);
}

bool box_overlaps_circle(const Rect& box, glm::dvec2 centre, double radius) {
    if (!(radius > 0.0)) return false;
    const glm::dvec2 d = centre - interact::closest_point(box, centre);
    if (d.x == 0.0 && d.y == 0.0) return true;   // the centre is in the (closed) box
    // |d| < r, compared as squares after scaling by a power of two (exact) so that neither
    // tiny nor huge numbers under- or overflow: touching stays exactly "not overlapping".
    const double largest = std::max({std::abs(d.x), std::abs(d.y), radius});
    if (!std::isfinite(largest)) return std::isinf(radius) && std::isfinite(d.x) && std::isfinite(d.y);
    const int e = std::ilogb(largest);
    const double x = std::ldexp(d.x, -e), y = std::ldexp(d.y, -e), r = std::ldexp(radius, -e);
    return x * x + y * y < r * r;
}

std::vector<std::uint32_t> overlapped_particles(const Rect& box, std::span<const ParticleRow> rows,
                                                const FluidSetup& fluids) {
    std::vector<std::uint32_t> ids;
    for (const ParticleRow& row : rows) {
        if (row.fluid >= fluids.lattice_mass.size())
            throw std::invalid_argument("particle " + std::to_string(row.id) + " has fluid " +
                                        std::to_string(row.fluid) + ", but the setup has " +
                                        std::to_string(fluids.lattice_mass.size()) + " fluids");
        const double r = particle_radius(row.mass, fluids.lattice_mass[row.fluid], fluids.spacing);
        if (box_overlaps_circle(box, glm::dvec2(row.x), r)) ids.push_back(row.id);
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

}  // namespace slosh

namespace slosh::interact {

Rect box_at(glm::dvec2 feet, double width, double height) {
    return {{feet.x - 0.5 * width, feet.y}, {feet.x + 0.5 * width, feet.y + height}};
}

Rect rect_of(const Obstacle& o) { return {glm::dvec2(o.min), glm::dvec2(o.max)}; }

bool boxes_overlap(const Rect& a, const Rect& b) {
    return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

bool contains(const Rect& outer, const Rect& inner) {
    return inner.min.x >= outer.min.x && inner.min.y >= outer.min.y && inner.max.x <= outer.max.x &&
           inner.max.y <= outer.max.y;
}

Rect intersection(const Rect& a, const Rect& b) {
    return {glm::max(a.min, b.min), glm::min(a.max, b.max)};
}

glm::dvec2 closest_point(const Rect& box, glm::dvec2 p) {
    return {std::clamp(p.x, box.min.x, box.max.x), std::clamp(p.y, box.min.y, box.max.y)};
}

double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

namespace {

// The shortest of the four axis pushes that clear `box` out of `keep_out`.
std::optional<Push> shortest_axis_push(const Rect& box, const Rect& keep_out) {
    const std::array<Push, 4> pushes{{
        {{0.0, keep_out.max.y - box.min.y}, {0.0, 1.0}},
        {{keep_out.max.x - box.min.x, 0.0}, {1.0, 0.0}},
        {{keep_out.min.x - box.max.x, 0.0}, {-1.0, 0.0}},
        {{0.0, keep_out.min.y - box.max.y}, {0.0, -1.0}},
    }};
    const auto length = [](const Push& p) { return std::abs(p.offset.x) + std::abs(p.offset.y); };
    // Ties go to the first in the list: up, right, left, down (so a body lands rather than sinks).
    const Push* best = &pushes[0];
    for (const Push& p : pushes)
        if (length(p) < length(*best)) best = &p;
    return *best;
}

}  // namespace

std::optional<Push> push_out_of_circle(const Rect& box, glm::dvec2 centre, double radius) {
    if (!box_overlaps_circle(box, centre, radius)) return std::nullopt;
    const glm::dvec2 q = closest_point(box, centre);
    const glm::dvec2 d = q - centre;
    const double dist = glm::length(d);
    if (dist > 0.0) {
        const glm::dvec2 n = d / dist;
        return Push{(radius - dist) * n, n};
    }
    // The centre is inside the box: clear the circle's bounding square along the shortest axis
    // (the closest point then lies on a face, exactly `radius` away).
    return shortest_axis_push(box, {centre - radius, centre + radius});
}

std::optional<Push> push_out_of_box(const Rect& box, const Rect& solid) {
    if (!boxes_overlap(box, solid)) return std::nullopt;
    return shortest_axis_push(box, solid);
}

bool blocked(const Rect& box, const Level& level) {
    if (!contains({{0.0, 0.0}, level.domain}, box)) return true;
    for (const Obstacle& o : level.solids) {
        if (o.shape == Obstacle::Shape::Box ? boxes_overlap(box, rect_of(o))
                                            : box_overlaps_circle(box, glm::dvec2(o.center), double(o.radius)))
            return true;
    }
    return false;
}

bool circle_blocked(glm::dvec2 p, double r, const Level& level) {
    if (p.x < r || p.y < r || p.x > level.domain.x - r || p.y > level.domain.y - r) return true;
    // The engine's own host distance to its solids (float, like the particles it places).
    for (const Obstacle& o : level.solids)
        if (double(geometry::signed_distance(o, glm::vec2(p))) < r) return true;
    return false;
}

}  // namespace slosh::interact
