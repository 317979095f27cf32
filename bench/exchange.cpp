// `slosh-bench exchange`: what live export and import cost (slosh/exchange.hpp). For each
// particle count, the same dam break runs in three modes, interleaved over several rounds so
// that the machine's noise hits all of them alike:
//   off     no export, no import;
//   full    every live particle's position, velocity, mass and fluid read back each frame,
//           and game-like writes: 1 % of the particles edited (velocity and mass), 16 added,
//           16 removed per frame;
//   region  the same attributes for the particles in a 0.2 m x 0.2 m box only (a player's
//           surroundings, compacted on the GPU), and the same writes restricted to its rows.
// Each frame is one substep (a game-step solver's frame: the worst case for the share the
// exchange takes). Reported per mode: wall and GPU ms per frame (medians over the rounds),
// GPU ms of the export and edit passes, bytes read back and written per frame, fence waits and
// blocking submissions per frame (the stall check: exactly 1 and 0).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "bench/common.hpp"
#include "bench/options.hpp"
#include "slosh/simulation.hpp"

namespace slosh::bench {

namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

constexpr int kWarmup = 3;
constexpr int kRounds = 3;
const std::vector<Attribute> kGameAttributes{Attribute::Position, Attribute::Velocity, Attribute::Mass, Attribute::Fluid};

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

enum class Mode { Off, Full, Region };
const char* name(Mode m) { return m == Mode::Off ? "off" : m == Mode::Full ? "full" : "region"; }

struct Run {
    double wall_ms = 0, gpu_ms = 0, export_ms = 0, edit_ms = 0, import_ms = 0;
    double export_bytes = 0, readback_bytes = 0, import_bytes = 0, rows = 0;
    double fence_waits_per_frame = 0, blocking_submits = 0;
};

Run run_mode(const Dam& dam, Mode mode, int frames, const std::string& device) {
    std::unique_ptr<Simulation> sim = profiled_simulation(dam.scene, device);
    const Box box{{0.15f, 0.0f}, {0.35f, 0.2f}};   // inside the column, at the bottom
    if (mode == Mode::Full) sim->set_particle_export({kGameAttributes, std::nullopt, 0});
    if (mode == Mode::Region) sim->set_particle_export({kGameAttributes, box, 0});
    const int n = dam.nx * dam.ny;
    // Game logic for one frame: edits to every 100th row, 16 spawns, 16 removals.
    std::uint64_t frame_no = 0;
    double import_bytes = 0, export_bytes = 0, rows = 0;
    auto game = [&](bool count) {
        sim->prepare();
        const ParticleExport* e = sim->particle_export();
        if (mode == Mode::Off || !e) return;
        std::vector<ParticleEdit> edits;
        const std::size_t stride = mode == Mode::Full ? 100 : 1;
        for (std::size_t r = 0; r < e->rows; r += stride)
            edits.push_back({e->ids()[r], kSetVelocity | kSetMass, {}, e->velocities()[r], e->masses()[r], 0});
        if (mode == Mode::Region) edits.resize(std::min<std::size_t>(edits.size(), std::max(1, n / 100)));
        std::vector<ParticleId> removals;
        for (std::size_t r = 0; r < e->rows && removals.size() < 16; r += std::max<std::size_t>(1, e->rows / 16))
            removals.push_back(e->ids()[r]);
        std::vector<ParticleSpawn> spawns;
        for (int k = 0; k < 16; ++k)
            spawns.push_back({{0.8f + 0.02f * float(k), 0.6f + 0.001f * float(frame_no % 50)}, {0.0f, 0.0f},
                              e->rows ? e->masses()[0] : 0.1f, 0});
        sim->edit_particles(edits);
        sim->remove_particles(removals);
        sim->add_particles(spawns);
        if (count) {
            import_bytes += double(edits.size() + removals.size() + spawns.size()) * 32.0;
            export_bytes += double(e->bytes());
            rows += double(e->rows);
        }
    };
    for (int k = 0; k < kWarmup; ++k) {
        game(false);
        sim->advance(false);
        ++frame_no;
    }
    sim->finish();
    const std::uint64_t fences0 = sim->fence_waits(), submits0 = sim->blocking_submits();
    std::vector<double> wall;
    for (int k = 0; k < frames; ++k) {
        const auto t0 = Clock::now();
        game(true);
        sim->advance(false);
        wall.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
        ++frame_no;
    }
    sim->finish();   // the last frames' waits count too: one wait per frame, whenever it happens
    const std::uint64_t fences = sim->fence_waits() - fences0;
    if (sim->validation_messages()) throw std::runtime_error("Vulkan validation messages during the benchmark");
    if (sim->blowup()) throw std::runtime_error(sim->blowup()->message());
    Run r;
    r.wall_ms = median(wall);
    const Profile prof = sim->profile();
    r.gpu_ms = prof.median_gpu_ms;
    for (const PassProfile& p : prof.passes) {
        if (p.name == "export") r.export_ms = p.median_ms;
        if (p.name == "edit") r.edit_ms = p.median_ms;
        if (p.name == "import") r.import_ms = p.median_ms;
    }
    r.export_bytes = export_bytes / frames;
    r.import_bytes = import_bytes / frames;
    r.rows = rows / frames;
    // What the GPU copies into host memory: whole columns (dead slots too) without a region.
    r.readback_bytes = mode == Mode::Full ? double(n) * (1 + 2 + 2 + 1 + 1) * 4 : r.export_bytes;
    r.fence_waits_per_frame = double(fences) / frames;
    r.blocking_submits = double(sim->blocking_submits() - submits0);
    return r;
}

json bench_size(int n_requested, const ExchangeBenchOptions& o) {
    const Dam dam = dam_scene(n_requested, 1);
    const int n = dam.nx * dam.ny;
    const int frames = std::clamp(int(double(o.frames) * 65536.0 / double(n)), 6, o.frames);
    std::map<Mode, std::vector<Run>> runs;
    for (int round = 0; round < kRounds; ++round)
        for (Mode m : {Mode::Off, Mode::Full, Mode::Region}) runs[m].push_back(run_mode(dam, m, frames, o.device));
    json r;
    r["n"] = n;
    r["frames_per_round"] = frames;
    r["rounds"] = kRounds;
    const double off_wall = median([&] { std::vector<double> v; for (const Run& x : runs[Mode::Off]) v.push_back(x.wall_ms); return v; }());
    const double off_gpu = median([&] { std::vector<double> v; for (const Run& x : runs[Mode::Off]) v.push_back(x.gpu_ms); return v; }());
    for (Mode m : {Mode::Off, Mode::Full, Mode::Region}) {
        auto med = [&](double Run::*field) {
            std::vector<double> v;
            for (const Run& x : runs[m]) v.push_back(x.*field);
            return median(v);
        };
        json j;
        j["wall_ms_per_frame"] = med(&Run::wall_ms);
        j["gpu_ms_per_frame"] = med(&Run::gpu_ms);
        j["overhead"] = med(&Run::gpu_ms) > 0 ? med(&Run::wall_ms) / med(&Run::gpu_ms) - 1.0 : 0.0;
        j["wall_vs_off"] = off_wall > 0 ? med(&Run::wall_ms) / off_wall : 0.0;
        j["gpu_vs_off"] = off_gpu > 0 ? med(&Run::gpu_ms) / off_gpu : 0.0;
        j["export_pass_gpu_ms"] = med(&Run::export_ms);
        j["edit_pass_gpu_ms"] = med(&Run::edit_ms);
        j["import_pass_gpu_ms"] = med(&Run::import_ms);
        j["export_bytes_per_frame"] = med(&Run::export_bytes);
        j["readback_bytes_per_frame"] = med(&Run::readback_bytes);
        j["import_bytes_per_frame"] = med(&Run::import_bytes);
        j["rows_per_frame"] = med(&Run::rows);
        j["fence_waits_per_frame"] = med(&Run::fence_waits_per_frame);
        j["blocking_submits"] = med(&Run::blocking_submits);
        r["modes"][name(m)] = j;
        std::fprintf(stderr,
                     "bench exchange N=%7d %-6s: wall %8.2f ms/frame (x%.3f of off), GPU %8.2f ms (export %.2f, edit %.2f), "
                     "%9.0f B out, %7.0f B in, %.2f fence waits/frame, %.0f blocking\n",
                     n, name(m), j["wall_ms_per_frame"].get<double>(), j["wall_vs_off"].get<double>(),
                     j["gpu_ms_per_frame"].get<double>(), j["export_pass_gpu_ms"].get<double>(),
                     j["edit_pass_gpu_ms"].get<double>(), j["export_bytes_per_frame"].get<double>(),
                     j["import_bytes_per_frame"].get<double>(), j["fence_waits_per_frame"].get<double>(),
                     j["blocking_submits"].get<double>());
    }
    return r;
}

}  // namespace

int run_exchange_bench(const ExchangeBenchOptions& o) {
    if (!output_file_free(o.out, o.overwrite)) return 1;
    for (int n : o.particles)
        if (n < 64 || n > (1 << 22)) {
            std::fprintf(stderr, "slosh-bench: --particles: %d is out of range; allowed: 64..%d\n", n, 1 << 22);
            return 1;
        }
    try {
        json doc = device_stamp(o.device);
        doc["kind"] = "exchange";
        doc["config"] = "dam break (slosh-bench sph's), one substep per frame; full: position, velocity, mass, fluid of "
                        "every particle + 1% edited, 16 added, 16 removed per frame; region: the same in a 0.2 x 0.2 m box";
        for (int n : o.particles) doc["sizes"].push_back(bench_size(n, o));
        write_json(o.out, doc);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slosh-bench: %s\n", e.what());
        return 1;
    }
}

}  // namespace slosh::bench
