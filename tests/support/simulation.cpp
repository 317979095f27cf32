#include "support/simulation.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace slosh::test {

std::unique_ptr<Simulation> start(const SceneConfig& scene, bool profile, int px) {
    auto r = Simulation::create(scene, {.validation = true, .profile = profile, .render_width = px, .render_height = px});
    if (!r) FAIL("cannot create the simulation: " << r.error());
    return std::move(r.value());
}

void check_validation(Simulation& sim) {
    for (const std::string& m : sim.validation_message_texts()) UNSCOPED_INFO(m);
    CHECK(sim.validation_messages() == 0);
}

}  // namespace slosh::test
