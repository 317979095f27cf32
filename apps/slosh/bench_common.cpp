#include "bench_common.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cli.hpp"
#include "gpu/context.hpp"

namespace slosh::cli {

bool output_file_free(const std::string& out, bool overwrite) {
    if (!std::filesystem::exists(out) || overwrite) return true;
    std::fprintf(stderr, "slosh: --out %s: the file exists; allowed: a new file, or pass --overwrite\n", out.c_str());
    return false;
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

void write_json(const std::string& path, const nlohmann::json& doc) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp);
        f << doc.dump(2) << "\n";
        if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, path);
    std::fprintf(stderr, "bench: wrote %s\n", path.c_str());
}

}  // namespace slosh::cli
