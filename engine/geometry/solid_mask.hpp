#pragma once
#include <cstdint>
#include <vector>

#include "slosh/scene.hpp"

namespace slosh::geometry {

// (W+2)*(H+2) bytes, 1 = solid: the border ring, and every interior cell whose centre
// ((i-0.5)h, (j-0.5)h) lies inside an obstacle (boxes inclusive of their edges,
// circles with |c - centre| <= radius). Shared input of the GPU solver and the reference.
std::vector<std::uint8_t> solid_mask(const GridConfig& cfg);

}  // namespace slosh::geometry
