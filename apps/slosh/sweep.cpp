// slosh sweep: the variants of a scene (a sweep file, docs/scenes.md "Sweeps") as independent
// runs, each into its own folder; or the command lines that make them, for GNU parallel or a
// cluster job array.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "slosh/output.hpp"

namespace fs = std::filesystem;

namespace slosh::cli {

namespace {

std::string quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-./=:,+") ==
                          std::string::npos)
        return s;
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The `slosh run` command line of one variant: absolute paths, so it runs from any folder.
std::string command(const std::string& program, const SweepOptions& o, const SweepRun& r) {
    const RunOptions& ro = o.run;
    std::string c = quote(program) + " run " + quote(fs::absolute(o.scene).lexically_normal().string());
    for (const std::string& s : r.variant.overrides) c += " --set " + quote(s);
    c += " --out " + quote((fs::absolute(o.out) / r.variant.name).lexically_normal().string());
    if (ro.frames > 0) c += " --frames " + std::to_string(ro.frames);
    if (!ro.size.empty()) c += " --size " + quote(ro.size);
    if (!ro.device.empty()) c += " --device " + quote(ro.device);
    if (ro.transparent) c += " --transparent";
    if (ro.no_obstacles) c += " --no-obstacles";
    if (ro.obstacle_layer) c += " --obstacle-layer";
    if (ro.profile) c += " --profile";
    if (ro.overwrite) c += " --overwrite";
    return c;
}

}  // namespace

int sweep(const SweepOptions& o, const std::string& program) {
    // Every variant is applied and validated, and every output folder checked, before any run.
    auto runs = load_sweep_runs(o.scene, o.sweep);
    if (!runs) return fail(runs.error());
    if (o.run.size.size())
        if (auto size = parse_size("--size", o.run.size); !size) return fail(size.error());
    if (o.run.frames > 0)
        for (std::size_t k = 0; k < runs->size(); ++k)
            if (auto ok = check_run_length("--frames", o.run.frames, (*runs)[k].scene); !ok)
                return fail(o.sweep + ": variants[" + std::to_string(k) + "] (" + (*runs)[k].variant.name +
                            "): " + ok.error());
    if (o.print) {
        for (const SweepRun& r : *runs) std::printf("%s\n", command(program, o, r).c_str());
        return 0;
    }
    for (const SweepRun& r : *runs)
        if (auto ok = check_output_dir(fs::path(o.out) / r.variant.name, o.run.overwrite); !ok) return fail(ok.error());
    std::fprintf(stderr, "slosh: sweep %s over %s: %zu variant(s) -> %s/<variant>/\n", o.sweep.c_str(), o.scene.c_str(),
                 runs->size(), o.out.c_str());
    int failed = 0;
    nlohmann::json summary = nlohmann::json::array();
    for (const SweepRun& r : *runs) {
        std::fprintf(stderr, "slosh: variant %s\n", r.variant.name.c_str());
        RunOptions ro = o.run;
        ro.scene = o.scene;
        ro.out = (fs::path(o.out) / r.variant.name).string();
        ro.overrides = r.variant.overrides;
        for (const std::string& w : scene_warnings(r.scene)) std::fprintf(stderr, "slosh: warning: %s\n", w.c_str());
        const int rc = run_scene(r.scene, ro);
        failed += rc != 0;
        summary.push_back({{"name", r.variant.name}, {"set", r.variant.overrides}, {"out", ro.out}, {"exit", rc}});
    }
    // sweep.json beside the variants' folders: which ran, with what, and how each ended.
    const fs::path path = fs::path(o.out) / "sweep.json", tmp = fs::path(o.out) / "sweep.json.tmp";
    std::error_code ec;
    fs::create_directories(o.out, ec);
    {
        std::ofstream f(tmp, std::ios::binary);
        f << nlohmann::json{{"scene", o.scene}, {"sweep", o.sweep}, {"variants", summary}}.dump(2) << "\n";
    }
    fs::rename(tmp, path, ec);
    if (ec) return fail(path.string() + ": cannot write (" + ec.message() + ")");
    std::fprintf(stderr, "slosh: sweep done: %zu variant(s), %d failed\n", runs->size(), failed);
    return failed ? 1 : 0;
}

}  // namespace slosh::cli
