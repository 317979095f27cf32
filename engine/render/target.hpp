#pragma once
// What a system draws into, and where it sits in the compositing order.
#include <vulkan/vulkan.h>

#include <cstdint>

namespace slosh::render {

// How a frame is drawn: bits mirrored by kernels/render.glsl STYLE_*, in every drawing
// kernel's push constants.
enum Style : std::uint32_t {
    kOpaque = 0,
    kTransparent = 1,      // the background has alpha 0; what is drawn gives alpha (straight)
    kNoObstacles = 2,      // obstacles are not drawn
    kObstaclesOnly = 4,    // only the obstacles are drawn (the obstacle layer)
};

// An RGBA8 image of width x height pixels, row 0 on top, gamma-encoded, straight alpha.
struct Target {
    VkDeviceAddress image = 0;
    int width = 0, height = 0;
    bool clear = false;   // true for the first layer: draw over the background, not the image
    std::uint32_t style = kOpaque;   // Style bits
};

// The compositing order, back to front (engine/render/compositor.cpp draws in this order).
enum class Layer {
    Dye,      // the grid's dye layers: smoke, steam, ink
    Liquid,   // the particle fluids
    Player,   // the sponge
    Hud,      // overlays on top of everything
};

}  // namespace slosh::render
