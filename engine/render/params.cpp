#include "render/params.hpp"

#include <algorithm>
#include <cmath>

#include "render/color.hpp"

namespace slosh::render {

RenderParams make_params(const RenderConfig& render, const std::vector<glm::vec3>& layer_colors) {
    RenderParams p{};
    const glm::vec4 bg = linear_rgba(render.background), ob = linear_rgba(render.obstacle_color);
    for (int c = 0; c < 4; ++c) {
        p.background[c] = bg[c];
        p.obstacle[c] = ob[c];
    }
    for (std::size_t l = 0; l < std::min<std::size_t>(layer_colors.size(), 8); ++l) {
        const glm::vec4 col = linear_rgba(layer_colors[l]);
        for (int c = 0; c < 3; ++c) p.colors[l][c] = col[c];
    }
    p.exposure = render.exposure;
    return p;
}

std::uint32_t packed_background(const RenderConfig& render) {
    auto byte = [](float srgb) { return std::uint32_t(std::lround(std::clamp(srgb, 0.0f, 1.0f) * 255.0f)); };
    return byte(render.background.x) | byte(render.background.y) << 8 | byte(render.background.z) << 16 | 0xff000000u;
}

}  // namespace slosh::render
