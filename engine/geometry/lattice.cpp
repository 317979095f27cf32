#include "geometry/lattice.hpp"

#include <cmath>

namespace slosh::geometry {

namespace {

// max(1, min(kMaxLatticePoints, n)) for a ratio n that may be NaN or infinite.
std::int64_t saturate(double n) {
    if (!(n >= 1.0)) return 1;   // also NaN
    if (!(n < double(kMaxLatticePoints))) return kMaxLatticePoints;
    return std::int64_t(n);
}

}  // namespace

std::int64_t lattice_points(double length, double spacing) {
    return saturate(std::floor(length / spacing + kLatticeTolerance));
}

std::int64_t lattice_points(glm::dvec2 size, double spacing) {
    return lattice_points(size.x, spacing) * lattice_points(size.y, spacing);
}

std::int64_t nozzle_slots(double width, double spacing) {
    return saturate(std::round(width / spacing));
}

}  // namespace slosh::geometry
