#pragma once
// The compositing order of a frame, in one place: the background, then every system that
// draws, back to front by render::Layer (dye, liquid, player, HUD). The first layer drawn
// clears to the background; the rest blend over what is there. `style` (render::Style) says
// whether the background is transparent and how obstacles are drawn; systems that draw
// nothing (System::draws()) are skipped. Each layer's drawing is a pass of its own in the
// profile ("render_dye", "render_liquid", "render_player", "render_hud"; "render" when nothing
// draws and the background is filled), of frame step `step`.
#include <cstdint>
#include <vector>

#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/recorder.hpp"

namespace slosh::render {

void composite(gpu::Recorder& rec, const std::vector<frame::System*>& systems, const gpu::Buffer& image, int width,
               int height, std::uint32_t packed_background, std::uint32_t style = 0, int step = 0);

}  // namespace slosh::render
