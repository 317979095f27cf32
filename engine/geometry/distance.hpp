#pragma once
// Signed distance to an obstacle (> 0 outside) and its unit gradient, in float: the host's
// copy of kernels/geometry.glsl solid_distance, for host code that collides with the scene
// (the bench's CPU baseline, the player). Inside a box the gradient points to the nearest
// face; at a tie the vertical normal wins (ties go to the bottom/top face). At a circle's
// centre the gradient is straight up.
#include <glm/vec2.hpp>

#include "slosh/scene.hpp"

namespace slosh::geometry {

float signed_distance(const Obstacle& o, glm::vec2 x, glm::vec2* gradient = nullptr);

}  // namespace slosh::geometry
