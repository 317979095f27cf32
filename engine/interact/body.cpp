#include "interact/body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "interact/geometry.hpp"

namespace slosh::interact {

namespace {

// Moves `value` towards `target` by at most `step`.
double approach(double value, double target, double step) {
    if (value < target) return std::min(value + step, target);
    return std::max(value - step, target);
}

// A body never moves more than this fraction of its smaller side in one substep, so it cannot
// skip over a solid (it must overlap anything it crosses) and the shortest push out of what it
// entered always points back the way it came.
constexpr double kSubstepFraction = 0.25;
// Passes of pushing out of solids per substep (a body wedged between solids settles in a few).
constexpr int kResolvePasses = 4;

}  // namespace

Body::Body(const PlayerConfig& config, const Level& level)
    : config_(config), level_(level), feet_(config.start),
      ground_cos_(std::cos(config.max_slope_deg * std::numbers::pi / 180.0)) {}

double Body::height() const { return crouching_ ? config_.crouch_height : config_.height; }

Rect Body::box() const { return box_at(feet_, config_.width, height()); }

void Body::place(glm::dvec2 feet, glm::dvec2 velocity) {
    feet_ = feet;
    velocity_ = velocity;
}

double Body::jump_speed(double fullness) const {
    return config_.jump_velocity * evaluate(config_.jump_curve, fullness);
}

double Body::ground_acceleration(double fullness) const {
    const double traction = config_.ground_friction * evaluate(config_.friction_curve, fullness) * config_.gravity;
    return std::min(config_.walk_acceleration, traction);
}

void Body::step(const PlayerInputs& inputs, double dt, double fullness) {
    update_crouch(inputs.crouch);
    walk(std::clamp(inputs.move, -1.0, 1.0), dt, fullness);
    jump(inputs.jump, fullness);
    fall(dt);
    move(velocity_ * dt);
}

void Body::update_crouch(bool crouch) {
    if (crouch) crouching_ = true;
    else if (crouching_ && room_to_stand()) crouching_ = false;
}

bool Body::room_to_stand() const { return !blocked(box_at(feet_, config_.width, config_.height), level_); }

void Body::walk(double move, double dt, double fullness) {
    const double top_speed = config_.max_walk_speed * (crouching_ ? config_.crouch_speed : 1.0);
    const double accel = grounded_ ? ground_acceleration(fullness) : config_.air_control * config_.walk_acceleration;
    velocity_.x = approach(velocity_.x, move * top_speed, accel * dt);
}

void Body::jump(bool pressed, double fullness) {
    if (!pressed || !grounded_) return;
    velocity_.y = jump_speed(fullness);
    grounded_ = false;
}

void Body::fall(double dt) {
    velocity_.y = std::max(velocity_.y - config_.gravity * dt, -config_.max_fall_speed);
}

void Body::move(glm::dvec2 displacement) {
    grounded_ = false;
    const double reach = kSubstepFraction * std::min(config_.width, height());
    const double longest = std::max(std::abs(displacement.x), std::abs(displacement.y));
    const int substeps = std::max(1, int(std::ceil(longest / reach)));
    const glm::dvec2 d = displacement / double(substeps);
    for (int i = 0; i < substeps; ++i) {
        move_along(0, d.x);
        move_along(1, d.y);
        resolve_overlaps();
    }
}

// Moves along one axis and stops at the face of the first box solid (or domain wall) it
// enters; a solid it already overlapped is left to resolve_overlaps().
void Body::move_along(int axis, double distance) {
    if (distance == 0.0) return;
    const Rect before = box();
    feet_[axis] += distance;
    for (const Obstacle& o : level_.solids) {
        if (o.shape != Obstacle::Shape::Box) continue;
        const Rect solid = rect_of(o);
        if (!boxes_overlap(box(), solid) || boxes_overlap(before, solid)) continue;
        const Rect now = box();
        glm::dvec2 normal{0.0};
        if (distance > 0.0) {
            feet_[axis] -= now.max[axis] - solid.min[axis];
            normal[axis] = -1.0;
        } else {
            feet_[axis] += solid.max[axis] - now.min[axis];
            normal[axis] = 1.0;
        }
        touch(normal);
    }
    keep_inside_domain();
}

void Body::resolve_overlaps() {
    for (int pass = 0; pass < kResolvePasses; ++pass)
        if (!push_out_of_solids()) break;
    keep_inside_domain();
}

// One pass of shortest pushes out of every circle and box solid; true when something moved.
bool Body::push_out_of_solids() {
    bool moved = false;
    for (const Obstacle& o : level_.solids) {
        const std::optional<Push> push =
            o.shape == Obstacle::Shape::Circle
                ? push_out_of_circle(box(), glm::dvec2(o.center), double(o.radius))
                : push_out_of_box(box(), rect_of(o));
        if (!push) continue;
        feet_ += push->offset;
        touch(push->normal);
        moved = true;
    }
    return moved;
}

// The domain is a closed box: walls, floor and ceiling. This runs last, so whatever the
// solids did the body never leaves the level.
void Body::keep_inside_domain() {
    const double half = 0.5 * config_.width;
    if (feet_.x - half < 0.0) {
        feet_.x = half;
        touch({1.0, 0.0});
    } else if (feet_.x + half > level_.domain.x) {
        feet_.x = level_.domain.x - half;
        touch({-1.0, 0.0});
    }
    if (feet_.y < 0.0) {
        feet_.y = 0.0;
        touch({0.0, 1.0});
    } else if (feet_.y + height() > level_.domain.y) {
        feet_.y = level_.domain.y - height();
        touch({0.0, -1.0});
    }
}

// A contact with a solid whose surface faces `normal`: stop moving into it; a surface that
// faces up within max_slope is ground.
void Body::touch(glm::dvec2 normal) {
    const double into = glm::dot(velocity_, normal);
    if (into < 0.0) velocity_ -= into * normal;
    if (normal.y >= ground_cos_) grounded_ = true;
}

}  // namespace slosh::interact
