#pragma once
// Helpers for tests that run the public Simulation (validation always on).
#include <memory>
#include <optional>

#include "slosh/frame_stats.hpp"
#include "slosh/simulation.hpp"

namespace slosh::test {

// A simulation of `scene` with validation on and a px x px image; FAILs the test when it
// cannot be created.
std::unique_ptr<Simulation> start(const SceneConfig& scene, bool profile = false, int px = 32);
// The same with frame statistics on and a 16 x 16 image.
std::unique_ptr<Simulation> start_with_stats(const SceneConfig& scene, bool profile = false);

// The newest of the frame statistics the simulation has ready (all of them taken), if any.
std::optional<FrameStats> last_frame_stats(Simulation& sim);

// CHECKs that the simulation saw no validation message (and shows the messages if it did).
void check_validation(Simulation& sim);

}  // namespace slosh::test
