#include "bench/common.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bench/options.hpp"
#include "gpu/context.hpp"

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
