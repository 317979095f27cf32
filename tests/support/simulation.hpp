#pragma once
// Helpers for tests that run the public Simulation (validation always on).
#include <memory>

#include "slosh/simulation.hpp"

namespace slosh::test {

// A simulation of `scene` with validation on and a px x px image; FAILs the test when it
// cannot be created.
std::unique_ptr<Simulation> start(const SceneConfig& scene, bool profile = false, int px = 32);

// CHECKs that the simulation saw no validation message (and shows the messages if it did).
void check_validation(Simulation& sim);

}  // namespace slosh::test
