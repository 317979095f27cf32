#pragma once
// The rendering parameters every drawing kernel reads: one std430 block, mirrored by
// kernels/render.glsl `RenderParams`, shared by the grid and the particles.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "slosh/scene.hpp"

namespace slosh::render {

struct RenderParams {
    float background[4];   // linear RGB
    float obstacle[4];
    float colors[8][4];    // grid: one per dye layer
    float exposure;        // grid: opacity per unit dye
    float pad[3];
};
static_assert(sizeof(RenderParams) == 176);

// From the scene's sRGB colours; `layer_colors` are the grid's dye layers (at most 8).
RenderParams make_params(const RenderConfig& render, const std::vector<glm::vec3>& layer_colors = {});

// The background as one packed RGBA8 pixel (gamma-encoded), for an image nothing draws on.
std::uint32_t packed_background(const RenderConfig& render);

}  // namespace slosh::render
