// Embedding slosh in a game loop: advance the simulation once per frame, render every
// fourth frame, and hand finished images to the game (here: count their bright pixels).
#include <cstdio>

#include "slosh/simulation.hpp"

int main() {
    slosh::SceneConfig scene = slosh::default_scene();
    scene.time.frames = 32;
    auto sim = slosh::Simulation::create(scene, {.render_width = 128, .render_height = 64});
    if (!sim) {
        std::fprintf(stderr, "%s\n", sim.error().c_str());
        return 1;
    }
    for (int frame = 0; frame < 32; ++frame) {
        // Game logic would run here, then:
        (*sim)->advance(/*render=*/frame % 4 == 0);
        while (auto image = (*sim)->take_image(/*wait=*/false)) {
            long bright = 0;
            for (std::size_t k = 0; k < image->rgba.size(); k += 4) bright += image->rgba[k] > 128;
            std::printf("frame %2d: %ld bright pixels\n", image->frame, bright);
        }
    }
    while (auto image = (*sim)->take_image(/*wait=*/true)) std::printf("frame %2d done\n", image->frame);
    if ((*sim)->blowup()) {
        std::fprintf(stderr, "%s\n", (*sim)->blowup()->message().c_str());
        return 1;
    }
    return 0;
}
