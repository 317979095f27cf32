#pragma once
// What a system draws into, and where it sits in the compositing order.
#include <vulkan/vulkan.h>

namespace slosh::render {

// An RGBA8 image of width x height pixels, row 0 on top, gamma-encoded.
struct Target {
    VkDeviceAddress image = 0;
    int width = 0, height = 0;
    bool clear = false;   // true for the first layer: draw over the background, not the image
};

// The compositing order, back to front (engine/render/compositor.cpp draws in this order).
enum class Layer {
    Dye,      // the grid's dye layers: smoke, steam, ink
    Liquid,   // the particle fluids
    Player,   // the sponge
    Hud,      // overlays on top of everything
};

}  // namespace slosh::render
