#pragma once
// Lattice rounding, defined once: how many points of a square lattice of `spacing` an edge
// holds, and how many slots a hose nozzle has. The scene's capacity check and the particle
// emitter both count with these functions, so the check counts exactly what is placed
// (docs/scenes.md "How particles are placed").
#include <cstdint>

#include <glm/vec2.hpp>

namespace slosh::geometry {

// A ratio length / spacing within this much below a whole number counts as that number, so
// float noise in a scene's numbers never drops a row (0.3 / 0.015 is 20, not 19.99999).
inline constexpr double kLatticeTolerance = 1e-3;

// Counts saturate here (a count this large is refused by the scene rules long before).
inline constexpr std::int64_t kMaxLatticePoints = std::int64_t(1) << 31;

// Points along an edge of `length` at `spacing`: max(1, floor(length / spacing + 1e-3)),
// the points sitting at (i + 1/2) spacing from the edge's start for i < n, so the lattice
// stays inside the edge (a length that is not a multiple of spacing leaves a gap under it).
// A non-positive or non-finite ratio gives 1; a huge one saturates at kMaxLatticePoints.
std::int64_t lattice_points(double length, double spacing);

// Points of a rectangle of `size` (the product of the two edges' counts; at most 2^62).
std::int64_t lattice_points(glm::dvec2 size, double spacing);

// Point (i, j) of the lattice of a rectangle whose lower-left corner is `min`.
inline glm::dvec2 lattice_point(glm::dvec2 min, std::int64_t i, std::int64_t j, double spacing) {
    return {min.x + (double(i) + 0.5) * spacing, min.y + (double(j) + 0.5) * spacing};
}

// Slots across a hose nozzle of `width` at `spacing`: max(1, round(width / spacing)),
// saturating at kMaxLatticePoints. Slots are width / n apart, centred on the nozzle.
std::int64_t nozzle_slots(double width, double spacing);

}  // namespace slosh::geometry
