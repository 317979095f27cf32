#include "geometry/solid_mask.hpp"

#include <glm/geometric.hpp>

namespace slosh::geometry {

static bool inside(const Obstacle& o, glm::vec2 c) {
    switch (o.shape) {
    case Obstacle::Shape::Box:
        return c.x >= o.min.x && c.x <= o.max.x && c.y >= o.min.y && c.y <= o.max.y;
    case Obstacle::Shape::Circle:
        return glm::length(c - o.center) <= o.radius;
    }
    return false;
}

std::vector<std::uint8_t> solid_mask(const GridConfig& cfg) {
    const int W = cfg.width, H = cfg.height, S = W + 2;
    const float h = cfg.h();
    std::vector<std::uint8_t> mask(std::size_t(S) * std::size_t(H + 2), 0);
    for (int j = 0; j < H + 2; ++j) {
        for (int i = 0; i < S; ++i) {
            bool solid = i == 0 || j == 0 || i == W + 1 || j == H + 1;
            const glm::vec2 c{(float(i) - 0.5f) * h, (float(j) - 0.5f) * h};
            for (const Obstacle& o : cfg.obstacles) solid = solid || inside(o, c);
            mask[std::size_t(i) + std::size_t(S) * std::size_t(j)] = solid ? 1 : 0;
        }
    }
    return mask;
}

}  // namespace slosh::geometry
