#pragma once
// The sponge's body: a box character in a side view (y up) that walks, jumps and crouches
// under gravity and collides with the level's solids (docs/player.md "Movement").
#include <glm/vec2.hpp>

#include "slosh/player.hpp"

namespace slosh::interact {

class Body {
public:
    Body(const PlayerConfig& config, const Level& level);

    // One fixed step of dt seconds; `fullness` picks the jump and friction factors.
    void step(const PlayerInputs& inputs, double dt, double fullness);

    Rect box() const;
    glm::dvec2 feet() const { return feet_; }
    glm::dvec2 velocity() const { return velocity_; }
    bool grounded() const { return grounded_; }
    bool crouching() const { return crouching_; }
    double height() const;

    // What the curves give at this fullness (exposed for tests and the HUD).
    double jump_speed(double fullness) const;
    double ground_acceleration(double fullness) const;

    // For tests: put the body somewhere (it is not checked against solids).
    void place(glm::dvec2 feet, glm::dvec2 velocity);

private:
    void update_crouch(bool crouch);
    bool room_to_stand() const;
    void walk(double move, double dt, double fullness);
    void jump(bool pressed, double fullness);
    void fall(double dt);
    void move(glm::dvec2 displacement);
    void move_along(int axis, double distance);
    void resolve_overlaps();
    bool push_out_of_solids();
    void keep_inside_domain();
    void touch(glm::dvec2 normal);

    const PlayerConfig& config_;
    const Level& level_;
    glm::dvec2 feet_{0.0};
    glm::dvec2 velocity_{0.0};
    bool grounded_ = false;
    bool crouching_ = false;
    double ground_cos_ = 0.0;  // cos(max_slope)
};

}  // namespace slosh::interact
