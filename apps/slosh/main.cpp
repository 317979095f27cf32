// slosh: the command-line front end. run | validate | devices (benches: slosh-bench)
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "slosh/output.hpp"
#include "slosh/scene.hpp"
#include "slosh/simulation.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace slosh::cli {

namespace {

// True when SLOSH_VALIDATION is set to a non-empty value other than "0".
bool validation_from_env() {
    const char* v = std::getenv("SLOSH_VALIDATION");
    return v && *v && std::string(v) != "0";
}

int fail(const std::string& message) {
    std::fprintf(stderr, "slosh: %s\n", message.c_str());
    return 1;
}

struct RunOptions {
    std::string scene;
    int frames = 0;
    std::string out = "frames";
    std::string size;
    std::string device;
    std::string dump;
    std::string inputs;
    bool profile = false;
    bool overwrite = false;
};

void progress(int done, int total, double elapsed_s) {
    if (!isatty(2)) return;
    const int width = 30;
    const int filled = total ? done * width / total : width;
    const double eta = done ? elapsed_s * (total - done) / done : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %d/%d frames, ETA %.0f s ", filled,
                 "##############################", width - filled, "", done, total, eta);
    if (done == total) std::fprintf(stderr, "\n");
}

int check_validation(const Simulation& sim) {
    if (sim.validation_messages() == 0) return 0;
    return fail(std::to_string(sim.validation_messages()) + " Vulkan validation message(s); see above");
}

// <out>/player.csv: one row per frame written (docs/player.md), through a temporary file so a
// reader never sees half of it.
Result<bool> write_player_csv_file(const fs::path& dir, const Simulation& sim, std::span<const PlayerRecord> records) {
    const fs::path path = dir / "player.csv", tmp = dir / ".player.csv.tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << sim.player_csv_header();
        for (const PlayerRecord& r : records) out << player_csv_row(r);
        out.close();
        if (!out) return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot be written");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot be written (" + ec.message() + ")");
    return true;
}

int run(const RunOptions& o) {
    // Everything that can be wrong with the input is checked before anything is written.
    Result<SceneConfig> scene = o.scene.empty() ? Result<SceneConfig>(default_scene()) : load_scene(o.scene);
    if (!scene) return fail(scene.error());
    if (!o.inputs.empty()) {
        if (!scene->player)
            return fail("--inputs " + o.inputs + ": the scene '" + scene->name +
                        "' has no player to drive; allowed: a scene with a \"player\" section (docs/scenes.md)");
        Result<InputTimeline> timeline = load_input_timeline(o.inputs);
        if (!timeline) return fail(timeline.error());
        scene->player->inputs = std::move(*timeline);
    }
    for (const std::string& w : scene_warnings(*scene)) std::fprintf(stderr, "slosh: warning: %s\n", w.c_str());
    SimulationOptions so;
    so.device = o.device;
    so.profile = o.profile;
    so.validation = validation_from_env();
    if (!o.size.empty()) {
        std::smatch m;
        const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
        if (!std::regex_match(o.size, m, pattern) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1 ||
            std::stoi(m[1]) > 8192 || std::stoi(m[2]) > 8192)
            return fail("--size: '" + o.size + "' is not a size; allowed: WxH with 1 <= W, H <= 8192, e.g. 512x512");
        so.render_width = std::stoi(m[1]);
        so.render_height = std::stoi(m[2]);
    }
    const int frames = o.frames > 0 ? o.frames : scene->time.frames;
    auto sim = Simulation::create(*scene, so);
    if (!sim) return fail(sim.error());
    // Both output folders are checked before any work; each is created (and its old frames
    // removed with --overwrite) only when its first file is written.
    if (auto r = check_output_dir(o.out, o.overwrite); !r) return fail(r.error());
    if (!o.dump.empty())
        if (auto r = check_output_dir(o.dump, o.overwrite); !r) return fail(r.error());
    bool dump_ready = false;

    Simulation& s = **sim;
    std::fprintf(stderr, "slosh: %s on %s (%s), %d frames -> %s/\n", scene->name.c_str(), s.device().name.c_str(),
                 s.device().type.c_str(), frames, o.out.c_str());
    FrameWriter writer(o.out, o.overwrite);
    std::vector<PlayerRecord> player_records;
    const auto start = Clock::now();
    int done = 0;
    for (int f = 0; f < frames; ++f) {
        if (!s.advance(true)) break;
        for (PlayerRecord& r : s.take_player_records()) player_records.push_back(std::move(r));
        if (!o.dump.empty()) {
            char stem[32];
            std::snprintf(stem, sizeof(stem), "frame_%05d", f);
            // The snapshots finish every frame in flight, so a blow-up in this frame is known
            // before anything of it is written: no output of any kind from a blown-up frame.
            const GridSnapshot grid = scene->grid ? s.snapshot() : GridSnapshot{};
            const ParticleSnapshot particles = scene->particles ? s.particle_snapshot() : ParticleSnapshot{};
            if (s.blowup()) break;
            if (!dump_ready) {
                if (auto r = prepare_output_dir(o.dump, o.overwrite); !r) return fail(r.error());
                dump_ready = true;
            }
            if (scene->grid)
                if (auto r = dump_grid(o.dump, stem, grid); !r) return fail(r.error());
            if (scene->particles)
                if (auto r = dump_particles(o.dump, stem, particles); !r) return fail(r.error());
        }
        while (auto img = s.take_image(false)) {
            writer.write(std::move(*img));
            progress(++done, frames, std::chrono::duration<double>(Clock::now() - start).count());
        }
    }
    while (auto img = s.take_image(true)) {
        writer.write(std::move(*img));
        progress(++done, frames, std::chrono::duration<double>(Clock::now() - start).count());
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    for (PlayerRecord& r : s.take_player_records()) player_records.push_back(std::move(r));
    auto written = writer.close();
    if (!written) return fail(written.error());
    // The player's rows of the frames written, and none of a blown-up frame.
    if (scene->player && *written > 0) {
        player_records.resize(std::min(player_records.size(), std::size_t(*written)));
        if (auto r = write_player_csv_file(o.out, s, player_records); !r) return fail(r.error());
    }
    if (s.blowup()) return fail(s.blowup()->message());

    const int steps = done * scene->time.steps_per_frame;
    std::fprintf(stderr, "slosh: %d frames written, %d steps, %.2f ms/step, %.2f ms/frame\n", *written, steps,
                 steps ? 1e3 * seconds / steps : 0.0, done ? 1e3 * seconds / done : 0.0);
    if (auto ps = s.particle_stats())
        std::fprintf(stderr, "slosh: %u particles alive, %d substeps per step at the end, %llu emissions refused "
                             "(capacity %d)\n", ps->alive, ps->substeps, (unsigned long long)ps->refused,
                     scene->particles->capacity);
    if (auto ps = s.particle_stats(); ps && ps->capped_steps)
        std::fprintf(stderr, "slosh: warning: particles: %llu step(s) needed more than 1000 substeps and ran at 1000, each "
                             "substep longer than the stable one; lower time.dt or raise particles.cfl\n",
                     (unsigned long long)ps->capped_steps);
    if (o.profile) {
        const Profile p = s.profile();
        std::fprintf(stderr, "profile: %d frames, GPU %.3f ms/frame (median), %.0f dispatches/frame\n", p.frames,
                     p.median_gpu_ms, p.median_dispatches);
        std::fprintf(stderr, "  %-20s %10s %11s\n", "pass", "ms/frame", "dispatches");
        for (const PassProfile& pp : p.passes)
            std::fprintf(stderr, "  %-20s %10.3f %11.0f\n", pp.name.c_str(), pp.median_ms, pp.median_dispatches);
        std::string list;
        for (const std::string& n : s.step_passes()) list += (list.empty() ? "" : " ") + n;
        std::printf("passes per step: %s\n", list.c_str());
    }
    return check_validation(s);
}

int validate(const std::vector<std::string>& files) {
    int bad = 0;
    for (const std::string& f : files) {
        auto scene = load_scene(f);
        if (scene) {
            for (const std::string& w : scene_warnings(*scene)) std::fprintf(stderr, "slosh: warning: %s\n", w.c_str());
            std::printf("%s: ok\n", f.c_str());
        } else {
            std::fprintf(stderr, "slosh: %s\n", scene.error().c_str());
            ++bad;
        }
    }
    return bad ? 1 : 0;
}

int devices() {
    auto list = list_devices();
    if (!list) return fail(list.error());
    for (const DeviceInfo& d : *list) {
        std::printf("[%d] %s (%s, Vulkan %s, %s, %.1f GiB device-local)%s%s\n", d.index, d.name.c_str(),
                    d.type.c_str(), d.api_version.c_str(), d.driver.c_str(),
                    double(d.device_local_bytes) / (1024.0 * 1024.0 * 1024.0), d.usable ? "" : " unusable: ",
                    d.usable ? "" : d.refusal.c_str());
    }
    return 0;
}

}  // namespace
}  // namespace slosh::cli

int main(int argc, char** argv) {
    using namespace slosh::cli;
    CLI::App app{"slosh: real-time multi-fluid simulation on Vulkan, headless"};
    app.require_subcommand(1);

    RunOptions ro;
    auto* run_cmd = app.add_subcommand("run", "run a scene and write PNG frames");
    run_cmd->add_option("scene", ro.scene, "scene JSON file (default: the built-in scene)");
    run_cmd->add_option("--frames", ro.frames, "frames to write (default: the scene's time.frames)")
        ->check(CLI::Range(1, 1000000));
    run_cmd->add_option("--out", ro.out, "folder for frame_NNNNN.png")->capture_default_str();
    run_cmd->add_option("--size", ro.size, "output size WxH (default: the scene's render.size)");
    run_cmd->add_option("--device", ro.device, "device index or part of its name (see `slosh devices`)");
    run_cmd->add_option("--dump", ro.dump, "also write each frame's raw fields as .npy into this folder");
    run_cmd->add_option("--inputs", ro.inputs,
                        "replay this input timeline ({\"inputs\": [...]}) instead of the scene's player.inputs");
    run_cmd->add_flag("--profile", ro.profile, "GPU time per pass (median) and the passes recorded");
    run_cmd->add_flag("--overwrite", ro.overwrite, "replace frames already in --out / --dump");

    std::vector<std::string> files;
    auto* validate_cmd = app.add_subcommand("validate", "check scene files without running them");
    validate_cmd->add_option("scenes", files, "scene JSON files")->required();

    auto* devices_cmd = app.add_subcommand("devices", "list Vulkan devices");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    if (*run_cmd) return run(ro);
    if (*validate_cmd) return validate(files);
    if (*devices_cmd) return devices();
    return 1;
}
