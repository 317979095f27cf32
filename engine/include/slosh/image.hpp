#pragma once
#include <cstdint>
#include <vector>

namespace slosh {

// A rendered frame: RGBA8, row 0 on top, gamma-encoded.
struct Image {
    int frame = 0;
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

}  // namespace slosh
