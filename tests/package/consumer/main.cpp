// A game's use of slosh: a scene built in code, a few frames, the images checked.
#include <glm/vec3.hpp>

#include <cstdio>
#include <cstdlib>

#include <slosh/simulation.hpp>
#include <slosh/version.hpp>

int main() {
    // glm's colour names are the game's to use: slosh defines nothing for its users.
    glm::vec3 ink{0.0f, 0.0f, 0.0f};
    ink.r = 0.95f;
    ink.g = 0.30f;
    ink.b = 0.10f;

    slosh::SceneConfig scene;
    scene.name = "consumer";
    slosh::GridConfig grid;
    grid.width = grid.height = 24;
    grid.layers.push_back({"ink", ink, 0.0f});
    slosh::Splat splat;
    splat.position = {0.5f, 0.5f};
    splat.radius = 0.12f;
    splat.layer = 0;
    splat.amount = 2.0f;
    splat.velocity = {0.4f, 0.0f};
    grid.splats.push_back(splat);
    scene.grid = grid;
    scene.render.width = scene.render.height = 32;

    auto sim = slosh::Simulation::create(scene, {.validation = true});
    if (!sim) {
        std::fprintf(stderr, "consumer: %s\n", sim.error().c_str());
        return 1;
    }
    constexpr int kFrames = 3;
    for (int f = 0; f < kFrames; ++f) (*sim)->advance(true);
    int images = 0, inked = 0;
    while (auto image = (*sim)->take_image(true)) {
        if (image->width != 32 || image->height != 32 || image->rgba.size() != 32u * 32u * 4u) {
            std::fprintf(stderr, "consumer: image %d is %dx%d\n", image->frame, image->width, image->height);
            return 1;
        }
        // The centre pixel shows the ink: much redder than the dark blue-grey background.
        const std::size_t c = (16u * 32u + 16u) * 4u;
        inked += image->rgba[c] > image->rgba[c + 2] + 40;
        ++images;
    }
    const std::size_t messages = (*sim)->validation_messages();
    std::printf("consumer: slosh %s, %d images, %d inked, %zu validation messages\n", slosh::version_string().c_str(),
                images, inked, messages);
    return images == kFrames && inked == kFrames && messages == 0 && (*sim)->blowup() == std::nullopt ? 0 : 1;
}
