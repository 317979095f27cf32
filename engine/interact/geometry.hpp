#pragma once
// Plain 2D geometry the player needs: boxes, circles, the level's solids.
#include <optional>

#include <glm/vec2.hpp>

#include "slosh/player.hpp"

namespace slosh::interact {

// The box of a body whose feet are centred at `feet`.
Rect box_at(glm::dvec2 feet, double width, double height);
Rect rect_of(const Obstacle& box_obstacle);

// Strict overlap of two boxes: their open interiors meet (touching faces do not overlap).
bool boxes_overlap(const Rect& a, const Rect& b);
// `inner` lies inside the closed box `outer`.
bool contains(const Rect& outer, const Rect& inner);
Rect intersection(const Rect& a, const Rect& b);

glm::dvec2 closest_point(const Rect& box, glm::dvec2 p);
// Distance from p to the segment [a, b].
double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b);

// A push that separates a body from a solid it overlaps: move the body by `offset`;
// `normal` is the unit direction of the push (from the solid towards the body).
struct Push {
    glm::dvec2 offset{0.0};
    glm::dvec2 normal{0.0};
};
// The shortest push out of a circle, none when the box does not overlap it.
std::optional<Push> push_out_of_circle(const Rect& box, glm::dvec2 centre, double radius);
// The shortest axis-aligned push out of a box, none when they do not overlap.
std::optional<Push> push_out_of_box(const Rect& box, const Rect& solid);

// The box overlaps a solid of the level or pokes out of its closed domain.
bool blocked(const Rect& box, const Level& level);
// A particle circle at p of radius r overlaps a solid or pokes out of the domain.
bool circle_blocked(glm::dvec2 p, double r, const Level& level);

}  // namespace slosh::interact
