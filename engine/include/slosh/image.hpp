#pragma once
#include <cstdint>
#include <vector>

namespace slosh {

// A rendered frame: RGBA8, row 0 on top, gamma-encoded; straight (not premultiplied) alpha,
// 255 everywhere unless SimulationOptions::transparent.
struct Image {
    int frame = 0;
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    // The obstacles alone, transparent, the same size (SimulationOptions::obstacles ==
    // ObstacleDrawing::Layer); empty otherwise.
    std::vector<std::uint8_t> obstacles;
};

}  // namespace slosh
