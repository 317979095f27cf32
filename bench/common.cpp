#include "bench/common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bench/options.hpp"
#include "gpu/context.hpp"
#include "sph/time_step.hpp"

namespace slosh::bench {

bool validation_from_env() {
    const char* v = std::getenv("SLOSH_VALIDATION");
    return v && *v && std::string(v) != "0";
}

bool output_file_free(const std::string& out, bool overwrite) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (out.empty()) {
        std::fprintf(stderr, "slosh-bench: --out: empty; allowed: a file name, e.g. bench.json\n");
        return false;
    }
    if (fs::exists(out, ec) && !overwrite) {
        std::fprintf(stderr, "slosh-bench: --out %s: the file exists; allowed: a new file, or pass --overwrite\n", out.c_str());
        return false;
    }
    // The folder must take the file now, not after the whole benchmark: try its temporary.
    const std::string probe = out + ".tmp";
    {
        std::ofstream f(probe);
        if (!f) {
            std::fprintf(stderr, "slosh-bench: --out %s: cannot write there; allowed: a file in an existing, writable folder\n",
                         out.c_str());
            return false;
        }
    }
    fs::remove(probe, ec);
    return true;
}

nlohmann::json device_stamp(const std::string& device) {
    auto ctx = gpu::Context::create({device, false});
    if (!ctx) throw std::runtime_error(ctx.error());
    const std::time_t t = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof(date), "%Y-%m-%d", std::gmtime(&t));
    return {{"device", (*ctx)->info().name},
            {"device_type", (*ctx)->info().type},
            {"driver", (*ctx)->info().driver},
            {"date", date}};
}

std::unique_ptr<Simulation> profiled_simulation(const SceneConfig& scene, const std::string& device) {
    SimulationOptions so;
    so.device = device;
    so.profile = true;
    so.validation = validation_from_env();
    auto sim = Simulation::create(scene, so);
    if (!sim) throw std::runtime_error(sim.error());
    return std::move(*sim);
}

// The dam break with about n particles: an nx x ny lattice (nx / ny = 5/6) of spacing s = h/2
// filling the same 0.5 x 0.6 m block, so h = 2 s shrinks as n grows and the tank, fixed in
// metres, holds more cells. The step is `substeps` substeps of the adaptive rule's bound for
// this h (CFL with the front's speed sqrt(2 g H), the viscous and force rules with |a| = g),
// so every size does the same substeps per step and each is stable.
Dam dam_scene(int n, int substeps) {
    Dam d;
    d.nx = std::max(2, int(std::lround(std::sqrt(double(n) * kBlockW / kBlockH))));
    d.ny = std::max(2, int(std::lround(double(n) / d.nx)));
    d.spacing = std::sqrt(kBlockW * kBlockH / (double(d.nx) * d.ny));
    SceneConfig& s = d.scene;
    s.name = "bench-sph-" + std::to_string(d.nx * d.ny);
    ParticleConfig p;
    p.domain = {float(kTankW), float(kTankH)};
    p.h = float(2.0 * d.spacing);
    p.spacing = float(d.spacing);
    p.capacity = d.nx * d.ny;
    // Viscosity at twice the stability floor for this h (docs/stability.md): nu = 0.01 h c,
    // so every size is the same fluid in units of its resolution.
    const float mu = float(0.01 * 1000.0 * double(p.h) * std::sqrt(800.0));
    p.fluids = {{"water", {0.15f, 0.45f, 0.95f}, 1000.0f, 800.0f, mu, 0.0f, 0.0f}};
    // The block's corners are whole lattice steps, so block_particles places exactly nx x ny.
    p.blocks = {{{0.0f, 0.0f}, {float(d.nx * d.spacing), float(d.ny * d.spacing)}, 0, {0.0f, 0.0f}}};
    p.substeps = substeps;
    const double g = 9.81;
    d.dt_substep = sph::adaptive_dt(p, std::sqrt(2.0 * g * kBlockH), g);
    s.particles = p;
    s.time.dt = float(d.dt_substep * std::max(substeps, 1));
    s.time.steps_per_frame = 1;
    s.render.width = s.render.height = 64;   // never rendered
    return d;
}

void write_json(const std::string& path, const nlohmann::json& doc) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp);
        f << doc.dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, path);
    std::fprintf(stderr, "slosh-bench: wrote %s\n", path.c_str());
}

}  // namespace slosh::bench
