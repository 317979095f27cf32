#include "support/simulation.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace slosh::test {

std::unique_ptr<Simulation> start(const SceneConfig& scene, bool profile, int px) {
    auto r = Simulation::create(scene, {.validation = true, .profile = profile, .render_width = px, .render_height = px});
    if (!r) FAIL("cannot create the simulation: " << r.error());
    return std::move(r.value());
}

std::unique_ptr<Simulation> start_with_stats(const SceneConfig& scene, bool profile) {
    auto r = Simulation::create(scene, {.validation = true, .profile = profile, .render_width = 16, .render_height = 16,
                                        .frame_stats = true});
    if (!r) FAIL("cannot create the simulation: " << r.error());
    return std::move(r.value());
}

std::optional<FrameStats> last_frame_stats(Simulation& sim) {
    std::optional<FrameStats> s;
    while (auto next = sim.take_frame_stats()) s = next;
    return s;
}

void check_validation(Simulation& sim) {
    for (const std::string& m : sim.validation_message_texts()) UNSCOPED_INFO(m);
    CHECK(sim.validation_messages() == 0);
}

}  // namespace slosh::test
