#pragma once
// The slosh command line: what the subcommands share.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slosh/result.hpp"
#include "slosh/scene.hpp"
#include "slosh/simulation.hpp"

namespace slosh::cli {

// True when SLOSH_VALIDATION is set to a non-empty value other than "0".
bool validation_from_env();
// Prints "slosh: <message>" to stderr; returns 1 (the exit status).
int fail(const std::string& message);
// Non-zero (and the message) when the simulation saw a validation message.
int check_validation(const Simulation& sim);
// "WxH" with 1 <= W, H <= 8192, for the option named `option`.
Result<std::pair<int, int>> parse_size(const std::string& option, const std::string& text);
// The scene file, or the built-in scene when `file` is empty, with `overrides` ("KEY=VALUE",
// --set) applied and checked like the file; warnings printed.
Result<SceneConfig> load(const std::string& file, const std::vector<std::string>& overrides = {});
// "scenes/x.json", or "(built-in default scene)".
std::string source_name(const std::string& file);
// `frames` frames of the scene's time.steps_per_frame steps each within kMaxStepsPerRun, the
// rule a file's time.frames obeys; `option` (--frames) names who asked for them.
Result<bool> check_run_length(const std::string& option, std::int64_t frames, const SceneConfig& scene);

// Progress on stderr: a bar on a terminal; otherwise a line every 10 % of the frames and at
// least every 10 s, so a CI or batch log shows the run advancing.
class Progress {
public:
    explicit Progress(int total);
    void update(int done);

private:
    int total_;
    bool tty_;
    double start_;
    double last_line_ = 0;
    int last_tenth_ = 0;
};

struct RunOptions {
    std::string scene;
    int frames = 0;
    std::string out = "frames";
    std::string size;
    std::string device;
    std::string dump;
    std::string vtk;
    std::string vtk_format = "xml";
    bool profile = false;
    bool overwrite = false;
    bool transparent = false;
    bool no_obstacles = false;
    bool obstacle_layer = false;
    std::vector<std::string> overrides;   // --set KEY=VALUE, in order
    std::string inputs;                   // --inputs FILE: the player's input timeline
};
int run(const RunOptions& o);
// The run of a scene already loaded (with o.overrides applied): run() and each sweep variant.
int run_scene(const SceneConfig& scene, const RunOptions& o);

// slosh sweep SCENE SWEEP.json --out DIR: every variant as an independent run into
// DIR/<variant>/, or (--print) the command lines that do the same, one per line.
struct SweepOptions {
    std::string scene, sweep, out;
    bool print = false;
    RunOptions run;   // frames, size, device, transparent, obstacles, profile, overwrite
};
int sweep(const SweepOptions& o, const std::string& program);

struct BakeOptions {
    std::string scene;
    std::string atlas;        // CxR
    std::string out;          // fx.png
    int start = 0;
    int every = 1;
    std::string tile;         // WxH
    int loop = 0;             // tiles cross-faded into the start
    bool transparent = false;
    bool no_obstacles = false;
    bool motion = false;
    std::string motion_source = "auto";
    float motion_scale = 0;   // 0: automatic
    std::string device;
    bool overwrite = false;
    std::vector<std::string> overrides;   // --set KEY=VALUE
};
int bake(const BakeOptions& o);

}  // namespace slosh::cli
