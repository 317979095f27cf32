#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <regex>

#include "cli.hpp"

namespace slosh::cli {

namespace {
double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

bool validation_from_env() {
    const char* v = std::getenv("SLOSH_VALIDATION");
    return v && *v && std::string(v) != "0";
}

int fail(const std::string& message) {
    std::fprintf(stderr, "slosh: %s\n", message.c_str());
    return 1;
}

int check_validation(const Simulation& sim) {
    if (sim.validation_messages() == 0) return 0;
    return fail(std::to_string(sim.validation_messages()) + " Vulkan validation message(s); see above");
}

Result<std::pair<int, int>> parse_size(const std::string& option, const std::string& text) {
    std::smatch m;
    const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
    if (!std::regex_match(text, m, pattern) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1 || std::stoi(m[1]) > 8192 ||
        std::stoi(m[2]) > 8192)
        return Result<std::pair<int, int>>::failure(
            ErrorKind::BadArgument,
            option + ": '" + text + "' is not a size; allowed: WxH with 1 <= W, H <= 8192, e.g. 512x512");
    return std::make_pair(std::stoi(m[1]), std::stoi(m[2]));
}

Result<SceneConfig> load(const std::string& file, const std::vector<std::string>& overrides) {
    Result<SceneConfig> scene = !file.empty()       ? load_scene(file, overrides)
                                : overrides.empty() ? Result<SceneConfig>(default_scene())
                                                    : apply_overrides(default_scene(), overrides);
    if (scene)
        for (const std::string& w : scene_warnings(*scene)) std::fprintf(stderr, "slosh: warning: %s\n", w.c_str());
    return scene;
}

std::string source_name(const std::string& file) { return file.empty() ? "(built-in default scene)" : file; }

Result<bool> check_run_length(const std::string& option, std::int64_t frames, const SceneConfig& scene) {
    const std::int64_t steps = frames * scene.time.steps_per_frame;
    if (steps <= kMaxStepsPerRun) return true;
    return Result<bool>::failure(ErrorKind::BadArgument,
                                 option + ": " + std::to_string(frames) + " frames x " +
                                     std::to_string(scene.time.steps_per_frame) + " steps_per_frame of " +
                                     scene_label(scene) + " = " + std::to_string(steps) +
                                     " steps; allowed: at most " + std::to_string(kMaxStepsPerRun) +
                                     " steps per run (frames x steps_per_frame)");
}

Progress::Progress(int total) : total_(total), tty_(isatty(2) != 0), start_(now_s()), last_line_(start_) {}

void Progress::update(int done) {
    const double t = now_s(), elapsed = t - start_;
    const double eta = done ? elapsed * (total_ - done) / done : 0.0;
    if (tty_) {
        const int width = 30;
        const int filled = total_ ? done * width / total_ : width;
        std::fprintf(stderr, "\r[%.*s%*s] %d/%d frames, ETA %.0f s ", filled, "##############################",
                     width - filled, "", done, total_, eta);
        if (done == total_) std::fprintf(stderr, "\n");
        return;
    }
    const int tenth = total_ ? done * 10 / total_ : 10;
    if (tenth <= last_tenth_ && t - last_line_ < 10.0 && done != total_) return;
    if (done == total_ && last_tenth_ == 10) return;
    last_tenth_ = tenth;
    last_line_ = t;
    std::fprintf(stderr, "slosh: %d/%d frames (%d%%), %.1f s, ETA %.0f s\n", done, total_,
                 total_ ? done * 100 / total_ : 100, elapsed, eta);
}

}  // namespace slosh::cli
