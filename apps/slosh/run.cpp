// slosh run: frames as PNG, the run's log (run.csv per frame, run.json at the end), and the raw
// state (--dump .npy, --vtk VTK XML).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "slosh/output.hpp"
#include "slosh/version.hpp"
#include "slosh/vtk.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace slosh::cli {

namespace {

// A CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string num(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.9g", v);
    return text;
}

// run.csv: one row per frame, written as the frames retire (each row flushed whole), into
// every folder given (the frames' and the dump's), each opened when its first row comes.
class RunCsv {
public:
    RunCsv(const SceneConfig& scene, std::vector<fs::path> dirs) : dirs_(std::move(dirs)) {
        // (Appended piece by piece: GCC 12 warns falsely about "literal" + std::string, bug 105329.)
        header_ = "frame,time,dt,steps,substeps";
        auto column = [&](const char* prefix, const std::string& name) {
            header_ += ',';
            header_ += csv_field(prefix + name);
        };
        if (scene.particles) {
            header_ += ",particles_alive";
            for (const FluidType& f : scene.particles->fluids) column("mass_", f.name);
            for (const FluidType& f : scene.particles->fluids) column("particles_", f.name);
            header_ += ",particle_max_speed";
        }
        if (scene.grid) {
            for (const DyeLayer& l : scene.grid->layers) column("dye_", l.name);
            header_ += ",grid_max_speed,pressure_solves,pressure_iterations,pressure_converged";
        }
        header_ += ",gpu_ms\n";
        particles_ = scene.particles.has_value();
        grid_ = scene.grid.has_value();
    }

    Result<bool> add(const FrameStats& s) {
        std::string row = std::to_string(s.frame) + "," + num(s.time) + "," + num(s.dt) + "," + std::to_string(s.steps) +
                          "," + std::to_string(s.substeps);
        if (particles_) {
            row += "," + std::to_string(s.particles_alive);
            for (double m : s.fluid_mass) row += "," + num(m);
            for (std::uint32_t n : s.fluid_particles) row += "," + std::to_string(n);
            row += "," + num(s.particle_max_speed);
        }
        if (grid_) {
            for (double d : s.dye_total) row += "," + num(d);
            row += "," + num(s.grid_max_speed) + "," + std::to_string(s.pressure_solves) + "," +
                   std::to_string(s.pressure_iterations) + "," + std::to_string(s.pressure_converged);
        }
        row += "," + (s.gpu_ms >= 0 ? num(s.gpu_ms) : std::string()) + "\n";
        if (files_.empty())
            for (const fs::path& d : dirs_) {
                files_.emplace_back(d / "run.csv", std::ios::binary | std::ios::trunc);
                files_.back() << header_;
            }
        for (std::size_t k = 0; k < files_.size(); ++k) {
            files_[k] << row << std::flush;
            if (!files_[k]) return Result<bool>::failure(ErrorKind::Io, (dirs_[k] / "run.csv").string() + ": cannot write");
        }
        ++rows_;
        return true;
    }
    int rows() const { return rows_; }

private:
    std::vector<fs::path> dirs_;
    std::string header_;
    bool particles_ = false, grid_ = false;
    std::vector<std::ofstream> files_;
    int rows_ = 0;
};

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

// A frame redone under time.on_blowup "halve_dt", and why.
struct Redo {
    int frame = 0;
    int halvings = 0;   // from this frame on, steps of time.dt / 2^halvings
    std::string why;    // the blow-up's message
};

bool same_folder(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

}  // namespace

int run(const RunOptions& o) {
    // Everything that can be wrong with the input is checked before anything is written.
    Result<SceneConfig> scene = load(o.scene, o.overrides);
    if (!scene) return fail(scene.error());
    if (!o.inputs.empty()) {
        if (!scene->player)
            return fail("--inputs " + o.inputs + ": the scene '" + scene->name +
                        "' has no player to drive; allowed: a scene with a \"player\" section (docs/scenes.md)");
        Result<InputTimeline> timeline = load_input_timeline(o.inputs);
        if (!timeline) return fail(timeline.error());
        scene->player->inputs = std::move(*timeline);
    }
    return run_scene(*scene, o);
}

int run_scene(const SceneConfig& loaded, const RunOptions& o) {
    const SceneConfig* scene = &loaded;
    SimulationOptions so;
    so.device = o.device;
    so.profile = o.profile;
    so.validation = validation_from_env();
    so.transparent = o.transparent;
    so.obstacles = o.obstacle_layer ? ObstacleDrawing::Layer
                   : o.no_obstacles ? ObstacleDrawing::Omit
                                    : ObstacleDrawing::Draw;
    so.frame_stats = true;
    if (!o.size.empty()) {
        auto size = parse_size("--size", o.size);
        if (!size) return fail(size.error());
        so.render_width = size->first;
        so.render_height = size->second;
    }
    const int frames = o.frames > 0 ? o.frames : scene->time.frames;
    if (auto r = check_run_length("--frames", frames, *scene); !r) return fail(r.error());
    auto sim = Simulation::create(*scene, so);
    if (!sim) return fail(sim.error());
    // Every output folder is checked before any work; each is created (and its old outputs
    // removed with --overwrite) only when its first file is written.
    if (auto r = check_output_dir(o.out, o.overwrite); !r) return fail(r.error());
    if (!o.dump.empty())
        if (auto r = check_output_dir(o.dump, o.overwrite); !r) return fail(r.error());
    if (!o.vtk.empty())
        if (auto r = check_output_dir(o.vtk, o.overwrite); !r) return fail(r.error());
    bool dump_ready = false;
    std::optional<VtkSeries> vtk;
    if (!o.vtk.empty()) vtk.emplace(o.vtk, o.vtk_format == "vtu" ? VtkFormat::Unstructured : VtkFormat::ImageAndPoly, o.overwrite);
    std::vector<fs::path> csv_dirs{o.out};
    if (!o.dump.empty() && !same_folder(o.dump, o.out)) csv_dirs.emplace_back(o.dump);
    RunCsv csv(*scene, csv_dirs);

    std::unique_ptr<Simulation> current = std::move(*sim);
    std::fprintf(stderr, "slosh: %s on %s (%s), %d frames -> %s/\n", scene->name.c_str(),
                 current->device().name.c_str(), current->device().type.c_str(), frames, o.out.c_str());
    FrameWriter writer(o.out, o.overwrite);
    Progress progress(frames);
    const auto start = Clock::now();
    int done = 0;
    std::string error;
    auto drain = [&](Simulation& s, bool wait) {
        while (auto img = s.take_image(wait)) {
            writer.write(std::move(*img));
            progress.update(++done);
        }
        while (auto st = s.take_frame_stats())
            if (auto r = csv.add(*st); !r && error.empty()) error = r.error();
    };
    std::vector<PlayerRecord> player_records;
    // time.on_blowup "halve_dt": a frame that blows up is redone with every step split in two,
    // from the state before it. That state is rebuilt by replaying the frames before it in a new
    // simulation, unrendered and with the refinements they ran at: the same scene on the same
    // device gives the same state (docs/stability.md "When a frame blows up").
    std::vector<Redo> redos;
    auto refinement_at = [&](int frame) {
        int h = 0;
        for (const Redo& r : redos)
            if (r.frame <= frame) h = r.halvings;
        return h;
    };
    for (int first = 0;;) {
        Simulation& s = *current;
        for (int f = first; f < frames && error.empty(); ++f) {
            if (!s.advance(true)) break;
            for (PlayerRecord& r : s.take_player_records()) player_records.push_back(std::move(r));
            if (!o.dump.empty() || vtk) {
                char stem[32];
                std::snprintf(stem, sizeof(stem), "frame_%05d", f);
                // The snapshots finish every frame in flight, so a blow-up in this frame is known
                // before anything of it is written: no output of any kind from a blown-up frame.
                const GridSnapshot grid = scene->grid ? s.snapshot() : GridSnapshot{};
                const ParticleSnapshot particles = scene->particles ? s.particle_snapshot() : ParticleSnapshot{};
                if (s.blowup()) break;
                if (!o.dump.empty()) {
                    if (!dump_ready) {
                        if (auto r = prepare_output_dir(o.dump, o.overwrite); !r) return fail(r.error());
                        dump_ready = true;
                    }
                    if (scene->grid)
                        if (auto r = dump_grid(o.dump, stem, grid); !r) return fail(r.error());
                    if (scene->particles)
                        if (auto r = dump_particles(o.dump, stem, particles); !r) return fail(r.error());
                }
                if (vtk) {
                    if (scene->grid)
                        if (auto r = vtk->add_grid(f, s.time(), grid, scene->grid->h()); !r) return fail(r.error());
                    if (scene->particles)
                        if (auto r = vtk->add_particles(f, s.time(), particles); !r) return fail(r.error());
                }
            }
            drain(s, false);
        }
        drain(s, true);
        s.finish();
        drain(s, false);
        for (PlayerRecord& r : s.take_player_records()) player_records.push_back(std::move(r));
        if (!s.blowup() || !error.empty() || scene->time.on_blowup != BlowupPolicy::HalveDt) break;
        const int bad = s.blowup()->frame, halvings = s.time_refinement() + 1;
        if (halvings > scene->time.max_halvings) break;
        std::fprintf(stderr, "slosh: warning: frame %d blew up (%s); redoing it with steps of time.dt / %d (halving %d of "
                             "time.max_halvings %d)\n",
                     bad, s.blowup()->message().c_str(), 1 << halvings, halvings, scene->time.max_halvings);
        redos.push_back({bad, halvings, s.blowup()->message()});
        if (const int rc = check_validation(s)) return rc;   // its messages go with it
        auto again = Simulation::create(*scene, so);
        if (!again) return fail(again.error());
        Simulation& r = **again;
        for (int f = 0; f < bad; ++f) {
            r.set_time_refinement(refinement_at(f));
            if (!r.advance(false))
                return fail("frame " + std::to_string(f) + " blew up when replayed (" + r.blowup()->message() +
                            ") although it ran before: the run is not deterministic on this device");
            r.take_player_records();
        }
        r.finish();
        if (r.blowup())
            return fail("the replay blew up (" + r.blowup()->message() +
                        ") although its frames ran before: the run is not deterministic on this device");
        while (r.take_frame_stats()) {
        }
        r.take_player_records();
        r.set_time_refinement(halvings);
        player_records.resize(std::min(player_records.size(), std::size_t(bad)));
        first = bad;
        current = std::move(*again);
    }
    Simulation& s = *current;
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    auto written = writer.close();
    if (!written && error.empty()) error = written.error();
    // The player's rows of the frames written, and none of a blown-up frame.
    if (scene->player && written && *written > 0) {
        player_records.resize(std::min(player_records.size(), std::size_t(*written)));
        if (auto r = write_player_csv_file(o.out, s, player_records); !r && error.empty()) error = r.error();
    }

    long steps = 0;
    for (int f = 0; f < done; ++f) steps += long(scene->time.steps_per_frame) << refinement_at(f);
    if (error.empty() && !s.blowup()) {
        std::fprintf(stderr, "slosh: %d frames written, %ld steps, %.2f ms/step, %.2f ms/frame\n", *written, steps,
                     steps ? 1e3 * seconds / steps : 0.0, done ? 1e3 * seconds / done : 0.0);
        if (auto ps = s.particle_stats())
            std::fprintf(stderr, "slosh: %u particles alive, %d substeps per step at the end, %llu emissions refused "
                                 "(capacity %d)\n", ps->alive, ps->substeps, (unsigned long long)ps->refused,
                         scene->particles->capacity);
        if (auto ps = s.particle_stats(); ps && ps->capped_steps)
            std::fprintf(stderr, "slosh: warning: particles: %llu step(s) needed more than 1000 substeps and ran at 1000, "
                                 "each substep longer than the stable one; lower time.dt or raise particles.cfl\n",
                         (unsigned long long)ps->capped_steps);
    }

    // run.json, beside the frames, once any frame was written: what ran, where, how it ended.
    if (written && *written > 0) {
        nlohmann::json j;
        j["slosh"] = {{"version", std::string(version())}, {"git", std::string(git_describe())}};
        j["scene"] = {{"name", scene->name},
                      {"source", source_name(o.scene)},
                      {"seed", scene->seed},
                      {"overrides", o.overrides},
                      {"definition", nlohmann::json::parse(to_json(*scene), nullptr, false)}};
        const DeviceInfo& d = s.device();
        j["device"] = {{"name", d.name}, {"type", d.type}, {"driver", d.driver}, {"api_version", d.api_version}};
        j["options"] = {{"frames", frames},
                        {"size", {so.render_width > 0 ? so.render_width : scene->render.width,
                                  so.render_height > 0 ? so.render_height : scene->render.height}},
                        {"transparent", o.transparent},
                        {"obstacles", o.obstacle_layer ? "layer" : o.no_obstacles ? "omitted" : "drawn"},
                        {"out", o.out},
                        {"dump", o.dump},
                        {"vtk", o.vtk},
                        {"vtk_format", o.vtk.empty() ? "" : o.vtk_format},
                        {"profile", o.profile},
                        {"validation", so.validation},
                        {"device", o.device}};
        j["status"] = s.blowup() ? "blow-up" : error.empty() ? "ok" : "error";
        j["message"] = s.blowup() ? s.blowup()->message() : error;
        // Each frame redone under time.on_blowup "halve_dt": from it on, steps of dt / 2^halvings.
        j["redone"] = nlohmann::json::array();
        for (const Redo& r : redos) j["redone"].push_back({{"frame", r.frame}, {"halvings", r.halvings}, {"blowup", r.why}});
        nlohmann::json totals = {{"frames_written", *written},
                                 {"steps", steps},
                                 {"simulated_seconds", s.time()},
                                 {"wall_seconds", seconds},
                                 {"ms_per_frame", done ? 1e3 * seconds / done : 0.0},
                                 {"csv_rows", csv.rows()},
                                 {"validation_messages", s.validation_messages()},
                                 {"device_bytes", s.device_bytes()}};
        if (auto ps = s.particle_stats()) {
            totals["particles_alive"] = ps->alive;
            totals["emissions_refused"] = ps->refused;
            totals["capped_steps"] = ps->capped_steps;
        }
        if (o.profile) totals["median_gpu_ms_per_frame"] = s.profile().median_gpu_ms;
        j["totals"] = totals;
        const fs::path path = fs::path(o.out) / "run.json", tmp = fs::path(o.out) / "run.json.tmp";
        {
            std::ofstream out(tmp, std::ios::binary);
            out << j.dump(2) << "\n";
            if (!out && error.empty()) error = path.string() + ": cannot write";
        }
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec && error.empty()) error = path.string() + ": cannot write (" + ec.message() + ")";
    }
    if (!error.empty()) return fail(error);
    if (s.blowup())
        return fail(s.blowup()->message() +
                    (redos.empty() ? std::string()
                                   : " (after " + std::to_string(redos.size()) + " redo(s) with the step halved; " +
                                         "time.max_halvings " + std::to_string(scene->time.max_halvings) + ")"));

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

}  // namespace slosh::cli
