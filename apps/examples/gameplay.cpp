// Game logic on a running simulation: the default level with the sponge driven by a small
// "controller" (decisions from what the game sees, not a timeline), particles read back every
// frame around the sponge without stalling the GPU, and writes back: a splash when the sponge
// lands. Usage: slosh_gameplay [frames] (default 480); prints one line every 30 frames.
#include <cstdio>
#include <cstdlib>

#include "slosh/simulation.hpp"

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::atoi(argv[1]) : 480;
    slosh::SceneConfig scene = slosh::default_scene();   // the level: pool, spout, oil basin
    scene.player->inputs = {};                            // this program is the controller
    auto created = slosh::Simulation::create(scene, {.render_width = 192, .render_height = 96});
    if (!created) {
        std::fprintf(stderr, "%s\n", created.error().c_str());
        return 1;
    }
    slosh::Simulation& sim = **created;

    enum class Goal { ToPool, Soak, ToBasin, Pour } goal = Goal::ToPool;
    bool was_grounded = true;
    for (int frame = 0; frame < frames; ++frame) {
        // Read what the GPU finished (frames_in_flight() frames ago) before deciding.
        sim.prepare();
        const slosh::Player& p = *sim.player();
        const glm::dvec2 at = p.position();
        const slosh::Rect box = p.box();

        // The fluid around the sponge, from this program's own export (owner 0): the rows in
        // a box 0.1 m around the sponge, compacted on the GPU.
        const glm::vec2 margin{0.1f};
        sim.set_particle_export({{slosh::Attribute::Position, slosh::Attribute::Fluid},
                                 slosh::Box{glm::vec2(box.min) - margin, glm::vec2(box.max) + margin}, 512});
        int water_near = 0;
        if (const slosh::ParticleExport* e = sim.particle_export())
            for (std::uint32_t f : e->fluids()) water_near += f == 0;

        // The controller: walk to the pool, soak until full, carry it to the basin, pour.
        slosh::PlayerInputs in;
        switch (goal) {
        case Goal::ToPool:
            in.move = -1;
            if (at.x < 0.3) goal = Goal::Soak;
            break;
        case Goal::Soak:
            in.absorb = true;
            if (p.fullness() > 0.95 || (frame > 200 && water_near == 0)) goal = Goal::ToBasin;
            break;
        case Goal::ToBasin:
            in.move = at.x < 1.45 ? 1.0 : 0.35;
            in.jump = p.grounded() && ((at.x > 0.42 && at.x < 0.5) || (at.x > 1.05 && at.x < 1.12));
            if (at.x > 1.56) goal = Goal::Pour;
            break;
        case Goal::Pour:
            in.release = true;
            break;
        }
        sim.set_player_input(in);

        // A splash where the sponge lands: an impulse on the fluid, applied next frame.
        if (p.grounded() && !was_grounded)
            sim.push_particles(glm::vec2(at) + glm::vec2(0.0f, 0.03f), 0.12f, {0.0f, 0.6f});
        was_grounded = p.grounded();

        if (!sim.advance(/*render=*/false)) break;
        if (frame % 30 == 0)
            std::printf("frame %3d: x %.2f m, %3.0f %% full, %d water particles near, goal %d\n", frame, at.x,
                        100.0 * p.fullness(), water_near, int(goal));
    }
    sim.finish();
    if (sim.blowup()) {
        std::fprintf(stderr, "%s\n", sim.blowup()->message().c_str());
        return 1;
    }
    std::printf("done: %.0f %% full, %llu fence waits over %d frames\n", 100.0 * sim.player()->fullness(),
                (unsigned long long)sim.fence_waits(), sim.frames_submitted());
    return 0;
}
