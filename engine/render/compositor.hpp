#pragma once
// The compositing order of a frame, in one place: the background, then every system that
// draws, back to front by render::Layer (dye, liquid, player, HUD). The first layer drawn
// clears to the background; the rest blend over what is there.
#include <cstdint>
#include <vector>

#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/recorder.hpp"

namespace slosh::render {

void composite(gpu::Recorder& rec, const std::vector<frame::System*>& systems, const gpu::Buffer& image, int width,
               int height, std::uint32_t packed_background);

}  // namespace slosh::render
