#pragma once
// What every bench of `slosh-bench` shares: the output-file rule, the device and date stamp, the
// atomic JSON write.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "slosh/simulation.hpp"

namespace slosh::bench {

// False (with a message on stderr) when `out` exists and `overwrite` is off, or when its
// folder does not exist or cannot be written: checked before any work starts.
bool output_file_free(const std::string& out, bool overwrite);

// {"device", "device_type", "driver", "date"} for the device `device` selects; throws
// std::runtime_error with the device-choice message when there is none.
nlohmann::json device_stamp(const std::string& device);

// A simulation with GPU timestamps on (validation as SLOSH_VALIDATION says); throws
// std::runtime_error with the engine's message when it cannot be created.
std::unique_ptr<Simulation> profiled_simulation(const SceneConfig& scene, const std::string& device);

// The dam break of `slosh-bench sph` and `exchange`: a 0.5 m x 0.6 m water column in the
// corner of a 1.6 m x 0.8 m tank (scenes/dam_break.json), resolved with about n particles.
struct Dam {
    SceneConfig scene;
    int nx = 0, ny = 0;
    double spacing = 0, dt_substep = 0;
};
inline constexpr double kTankW = 1.6, kTankH = 0.8, kBlockW = 0.5, kBlockH = 0.6;
Dam dam_scene(int n, int substeps);

// Writes `doc` to `path` through a temporary file and a rename: never half a file.
void write_json(const std::string& path, const nlohmann::json& doc);

}  // namespace slosh::bench
