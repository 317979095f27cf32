#include "render/compositor.hpp"

#include <algorithm>

namespace slosh::render {

namespace {

const char* pass_name(Layer layer) {
    switch (layer) {
        case Layer::Dye: return "render_dye";
        case Layer::Liquid: return "render_liquid";
        case Layer::Player: return "render_player";
        case Layer::Hud: return "render_hud";
    }
    return "render";
}

}  // namespace

void composite(gpu::Recorder& rec, const std::vector<frame::System*>& systems, const gpu::Buffer& image, int width,
               int height, std::uint32_t packed_background, std::uint32_t style, int step) {
    // The obstacle layer (kObstaclesOnly) is drawn by the solvers, which own the obstacles;
    // the player and the HUD are not obstacles.
    const bool obstacles_only = (style & kObstaclesOnly) != 0;
    std::vector<const frame::System*> order;
    for (const frame::System* s : systems)
        if (s->draws() && (!obstacles_only || s->layer() == Layer::Dye || s->layer() == Layer::Liquid)) order.push_back(s);
    std::stable_sort(order.begin(), order.end(),
                     [](const frame::System* a, const frame::System* b) { return a->layer() < b->layer(); });
    Target target{image.address(), width, height, /*clear=*/true, style};
    if (order.empty()) {
        rec.pass("render", step);
        rec.fill(image, packed_background);
    }
    for (const frame::System* s : order) {
        rec.pass(pass_name(s->layer()), step);
        s->record_render(rec, target);
        target.clear = false;
    }
}

}  // namespace slosh::render
