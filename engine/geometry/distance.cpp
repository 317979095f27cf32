#include "geometry/distance.hpp"

#include <algorithm>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace slosh::geometry {

float signed_distance(const Obstacle& o, glm::vec2 x, glm::vec2* gradient) {
    glm::vec2 grad{0.0f, 1.0f};
    float dist;
    if (o.shape == Obstacle::Shape::Circle) {
        const glm::vec2 d = x - o.center;
        const float len = glm::length(d);
        if (len > 0.0f) grad = d / len;
        dist = len - o.radius;
    } else {
        const glm::vec2 c = 0.5f * (o.min + o.max), e = 0.5f * (o.max - o.min);
        const glm::vec2 q = glm::abs(x - c) - e;
        const glm::vec2 sgn{x.x < c.x ? -1.0f : 1.0f, x.y < c.y ? -1.0f : 1.0f};
        if (q.x > 0.0f || q.y > 0.0f) {
            const glm::vec2 out = glm::max(q, glm::vec2(0.0f));
            dist = glm::length(out);
            grad = sgn * out / dist;
        } else {
            grad = q.x > q.y ? glm::vec2(sgn.x, 0.0f) : glm::vec2(0.0f, sgn.y);   // inside: nearest face
            dist = std::max(q.x, q.y);
        }
    }
    if (gradient) *gradient = grad;
    return dist;
}

}  // namespace slosh::geometry
