// End-to-end tests of what `slosh run` and `slosh bake` write for games and pipelines: the
// per-frame log (run.csv) against the particle dump, run.json, progress lines in a log,
// --version, transparent frames and the obstacle layer, flipbook atlases (a tile is the single
// frame, byte for byte; the loop fades the end into the start), motion atlases, and VTK files
// read back (meshio for .vtu; an XML reader for .vti/.vtp) equal to the .npy dumps.
// Validation is on in every run; scenes are small (a few frames of 32-pixel images).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace fs = std::filesystem;
using namespace slosh::test;

namespace {

// Two particle fluids in a 0.6 m x 0.4 m tank, and a circle: 130 particles.
const char* kTwoFluids = R"({
  "name": "two_blocks",
  "time": { "dt": 0.016666666666666666, "frames": 4 },
  "render": { "size": [32, 32] },
  "particles": {
    "domain": [0.6, 0.4], "h": 0.04, "capacity": 256,
    "fluids": [ { "name": "water", "stiffness": 400, "viscosity": 3 },
                { "name": "oil", "rest_density": 800, "stiffness": 400, "viscosity": 3, "color": [0.9, 0.7, 0.1] } ],
    "obstacles": [ { "type": "circle", "center": [0.45, 0.25], "radius": 0.06 } ],
    "blocks": [ { "min": [0.0, 0.0], "max": [0.2, 0.2], "fluid": "water" },
                { "min": [0.2, 0.0], "max": [0.3, 0.1], "fluid": "oil" } ]
  }
})";

// A grid of 32 x 24 cells with two layers, a pushing emitter and a box; particles in the same
// domain (mixed); the flow changes visibly from frame to frame.
const char* kMixed = R"({
  "name": "mixed_small",
  "time": { "dt": 0.016666666666666666, "frames": 4 },
  "render": { "size": [32, 24] },
  "grid": {
    "size": [32, 24], "pressure_iterations": 10, "diffusion_iterations": 4,
    "layers": [ { "name": "smoke", "color": [0.8, 0.8, 0.85], "diffusion": 1e-4 }, { "name": "ink", "color": [0.9, 0.2, 0.3] } ],
    "obstacles": [ { "type": "box", "min": [0.6, 0.3], "max": [0.7, 0.5] } ],
    "emitters": [ { "position": [0.3, 0.1], "radius": 0.08, "layer": "smoke", "rate": 6, "force": [2, 12] } ],
    "splats": [ { "position": [1.0, 0.5], "radius": 0.1, "layer": "ink", "amount": 2, "velocity": [-2, 1] } ]
  },
  "particles": {
    "h": 0.05, "capacity": 256,
    "fluids": [ { "name": "water", "stiffness": 400, "viscosity": 3 } ],
    "blocks": [ { "min": [0.0, 0.0], "max": [0.25, 0.25] } ]
  }
})";

fs::path write_scene(const TempDir& dir, const char* text, const std::string& name) {
    const fs::path p = dir / name;
    write_text(p, text);
    return p;
}

double mean_abs_diff(const Rgba& a, int ax, int ay, const Rgba& b, int bx, int by, int w, int h) {
    double sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c) sum += std::abs(int(a.at(ax + x, ay + y)[c]) - int(b.at(bx + x, by + y)[c]));
    return sum / (w * h * 4);
}

nlohmann::json read_json(const fs::path& p) {
    INFO(p);
    auto j = nlohmann::json::parse(read_text(p), nullptr, false);
    REQUIRE(!j.is_discarded());
    return j;
}

}  // namespace

TEST_CASE("cli: run.csv gives every frame's time, steps and amount of each fluid, matching the particle dump",
          "[cli][stats]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kTwoFluids, "two.json");
    const Outcome o = run_cli({"run", scene.string(), "--frames", "4", "--out", "frames", "--dump", "raw"}, dir);
    REPORT(o);
    REQUIRE(o.rc == 0);
    const auto rows = read_csv(dir / "frames" / "run.csv");
    REQUIRE(rows.size() == 5);
    const std::vector<std::string> header{"frame", "time", "dt", "steps", "substeps", "particles_alive", "mass_water",
                                          "mass_oil", "particles_water", "particles_oil", "particle_max_speed", "gpu_ms"};
    REQUIRE(rows[0] == header);
    CHECK(read_text(dir / "raw" / "run.csv") == read_text(dir / "frames" / "run.csv"));   // the dump's copy
    for (int f = 0; f < 4; ++f) {
        INFO("frame " << f);
        const std::vector<std::string>& r = rows[std::size_t(f + 1)];
        REQUIRE(r.size() == header.size());
        CHECK(r[0] == std::to_string(f));
        CHECK(std::stod(r[1]) == Approx((f + 1) / 60.0));
        CHECK(std::stod(r[2]) == Approx(1 / 60.0));
        CHECK(r[3] == "1");
        CHECK(std::stoi(r[4]) >= 1);
        CHECK(r[11].empty());   // gpu_ms only with --profile
        const Npy dump = read_npy(dir / "raw" / frame_name(f, "_particles.npy"));
        REQUIRE(dump.shape.size() == 2);
        double mass[2] = {0, 0}, vmax = 0;
        int count[2] = {0, 0};
        for (std::size_t i = 0; i < dump.shape[0]; ++i) {
            const float* p = &dump.values[8 * i];
            mass[int(p[5])] += p[4];
            ++count[int(p[5])];
            vmax = std::max(vmax, std::hypot(double(p[2]), double(p[3])));
        }
        CHECK(std::stoul(r[5]) == dump.shape[0]);
        for (int k = 0; k < 2; ++k) {
            INFO("fluid " << k << ": csv " << r[std::size_t(6 + k)] << ", dump " << mass[k]);
            CHECK(std::abs(std::stod(r[std::size_t(6 + k)]) - mass[k]) <= 1e-5 * mass[k]);   // float sums
            CHECK(std::stoi(r[std::size_t(8 + k)]) == count[k]);
        }
        CHECK(std::stod(r[10]) == Approx(vmax).epsilon(1e-5));
    }

    const nlohmann::json j = read_json(dir / "frames" / "run.json");
    CHECK(j["status"] == "ok");
    CHECK(j["scene"]["name"] == "two_blocks");
    CHECK(j["scene"]["source"] == scene.string());
    CHECK(j["slosh"]["version"] == SLOSH_PROJECT_VERSION);
    CHECK(!j["device"]["name"].get<std::string>().empty());
    CHECK(!j["device"]["driver"].get<std::string>().empty());
    CHECK(j["options"]["frames"] == 4);
    CHECK(j["options"]["size"] == nlohmann::json::array({32, 32}));
    CHECK(j["totals"]["frames_written"] == 4);
    CHECK(j["totals"]["csv_rows"] == 4);
    CHECK(j["totals"]["particles_alive"] == std::stoi(rows[4][5]));
    CHECK(j["totals"]["validation_messages"] == 0);
}

TEST_CASE("cli: progress lines at a steady rate in a log, and --version", "[cli]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kTwoFluids, "two.json");
    // stderr is a file here, not a terminal: lines, not a bar.
    const Outcome o = run_cli({"run", scene.string(), "--frames", "20", "--size", "16x16", "--out", "frames"}, dir);
    REPORT(o);
    REQUIRE(o.rc == 0);
    CHECK(o.err.find('\r') == std::string::npos);
    const std::regex line(R"(slosh: (\d+)/20 frames \((\d+)%\), [0-9.]+ s, ETA [0-9]+ s)");
    std::vector<int> done;
    for (std::sregex_iterator it(o.err.begin(), o.err.end(), line), end; it != end; ++it) done.push_back(std::stoi((*it)[1]));
    // One line per 10 % at least (every second frame here), in order, ending at 20/20.
    REQUIRE(done.size() >= 10);
    CHECK(done.size() <= 20);
    CHECK(std::is_sorted(done.begin(), done.end()));
    CHECK(done.back() == 20);

    const Outcome v = run_cli({"--version"}, dir);
    REPORT(v);
    CHECK(v.rc == 0);
    CHECK(v.out.rfind(std::string("slosh ") + SLOSH_PROJECT_VERSION, 0) == 0);
}

TEST_CASE("cli: transparent frames, the obstacle layer, and an atlas tile equal to its single frame", "[cli][bake]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kTwoFluids, "two.json");
    const Outcome run = run_cli({"run", scene.string(), "--frames", "8", "--size", "32x24", "--out", "frames",
                                 "--transparent", "--obstacle-layer"},
                                dir);
    REPORT(run);
    REQUIRE(run.rc == 0);
    const Outcome bake = run_cli({"bake", scene.string(), "--atlas", "2x2", "--start", "1", "--every", "2", "--tile",
                                  "32x24", "--transparent", "--no-obstacles", "--out", "fx.png"},
                                 dir);
    REPORT(bake);
    REQUIRE(bake.rc == 0);
    const Rgba atlas = read_png(dir / "fx.png");
    REQUIRE(atlas.width == 64);
    REQUIRE(atlas.height == 48);
    int transparent = 0, opaque = 0;
    for (int k = 0; k < 4; ++k) {
        INFO("tile " << k << " = frame " << 1 + 2 * k);
        const Rgba frame = read_png(dir / "frames" / frame_name(1 + 2 * k));
        const Rgba layer = read_png(dir / "frames" / ("obstacles_0000" + std::to_string(1 + 2 * k) + ".png"));
        REQUIRE(frame.width == 32);
        REQUIRE(frame.height == 24);
        REQUIRE(layer.width == 32);
        const int x0 = (k % 2) * 32, y0 = (k / 2) * 24;
        bool equal = true;
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 32; ++x) {
                equal = equal && std::equal(frame.at(x, y), frame.at(x, y) + 4, atlas.at(x0 + x, y0 + y));
                transparent += frame.at(x, y)[3] == 0;
                opaque += frame.at(x, y)[3] == 255;
            }
        CHECK(equal);   // byte for byte: the same scene, device and size give the same frame
        // The circle (centre 0.45, 0.25 of 0.6 x 0.4; radius 0.06) is in the layer, not the frame.
        CHECK(int(layer.at(24, 9)[3]) == 255);
        CHECK(int(layer.at(2, 2)[3]) == 0);
        CHECK(int(frame.at(24, 9)[3]) == 0);
    }
    CHECK(transparent > 4 * 32 * 24 / 3);   // the empty tank
    CHECK(opaque > 100);                    // inside the liquid

    const nlohmann::json j = read_json(dir / "fx.json");
    CHECK(j["atlas"] == "fx.png");
    CHECK(j["layout"]["columns"] == 2);
    CHECK(j["layout"]["rows"] == 2);
    CHECK(j["layout"]["tile_size"] == nlohmann::json::array({32, 24}));
    CHECK(j["frames"]["first"] == 1);
    CHECK(j["frames"]["every"] == 2);
    CHECK(j["frames"]["last_tile"] == 7);
    CHECK(j["fps"].get<double>() == Approx(30.0));
    CHECK(j["loop"].is_null());
    CHECK(j["obstacles"] == "omitted");
    CHECK(j["scene"]["source"] == scene.string());
    CHECK(j["scene"]["definition"]["name"] == "two_blocks");

    // An existing atlas is never overwritten silently; bad layouts are refused before any work.
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"bake", scene.string(), "--atlas", "2x2", "--out", "fx.png"},
          std::vector<std::string>{"bake", scene.string(), "--atlas", "0x2", "--out", "new.png"},
          std::vector<std::string>{"bake", scene.string(), "--atlas", "2x2", "--loop", "4", "--out", "new.png"},
          std::vector<std::string>{"bake", scene.string(), "--atlas", "2x2", "--out", "new.jpg"}}) {
        const Outcome bad = run_cli(args, dir);
        REPORT(bad);
        CHECK(bad.rc != 0);
        CHECK(bad.err.find("allowed") != std::string::npos);
        CHECK(!fs::exists(dir / "new.png"));
        CHECK(!fs::exists(dir / "new.json"));
    }
}

TEST_CASE("cli: bake --loop fades the frames after the end into the start, so the last tile leads into the first",
          "[cli][bake]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kMixed, "mixed.json");
    // 8 tiles from frames 0..7; the loop fades frames 8..11 into tiles 0..3.
    const Outcome run = run_cli({"run", scene.string(), "--frames", "12", "--out", "frames"}, dir);
    REPORT(run);
    REQUIRE(run.rc == 0);
    const Outcome loop = run_cli({"bake", scene.string(), "--atlas", "4x2", "--loop", "4", "--out", "loop.png"}, dir);
    REPORT(loop);
    REQUIRE(loop.rc == 0);
    const Rgba atlas = read_png(dir / "loop.png");
    REQUIRE(atlas.width == 128);
    REQUIRE(atlas.height == 48);
    std::vector<Rgba> f;
    for (int k = 0; k < 12; ++k) f.push_back(read_png(dir / "frames" / frame_name(k)));
    auto tile_x = [](int k) { return (k % 4) * 32; };
    auto tile_y = [](int k) { return (k / 4) * 24; };

    // Each faded tile is the blend the sidecar states, to rounding: (1 - w) f[8 + i] + w f[i],
    // w = (i + 1) / 5, in linear light (opaque frames).
    for (int i = 0; i < 4; ++i) {
        const double w = (i + 1) / 5.0;
        int worst = 0;
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 32; ++x)
                for (int c = 0; c < 3; ++c) {
                    const double lin = (1 - w) * std::pow(f[std::size_t(8 + i)].at(x, y)[c] / 255.0, 2.2) +
                                       w * std::pow(f[std::size_t(i)].at(x, y)[c] / 255.0, 2.2);
                    const int expected = int(std::lround(std::pow(lin, 1 / 2.2) * 255));
                    worst = std::max(worst, std::abs(expected - int(atlas.at(tile_x(i) + x, tile_y(i) + y)[c])));
                }
        INFO("tile " << i);
        CHECK(worst <= 1);
    }
    for (int i = 4; i < 8; ++i) CHECK(mean_abs_diff(atlas, tile_x(i), tile_y(i), f[std::size_t(i)], 0, 0, 32, 24) == 0.0);

    // The seam: from the last tile (frame 7) back to the first. Without the loop it jumps over
    // the whole run (frame 7 to frame 0); with it, the first tile is mostly frame 8, the real
    // successor of frame 7.
    std::vector<double> steps;
    for (int k = 0; k + 1 < 8; ++k) steps.push_back(mean_abs_diff(f[std::size_t(k)], 0, 0, f[std::size_t(k + 1)], 0, 0, 32, 24));
    std::sort(steps.begin(), steps.end());
    const double step = steps[steps.size() / 2];
    const double jump = mean_abs_diff(f[7], 0, 0, f[0], 0, 0, 32, 24);
    const double seam = mean_abs_diff(atlas, tile_x(7), tile_y(7), atlas, tile_x(0), tile_y(0), 32, 24);
    INFO("median step between frames " << step << ", seam without loop " << jump << ", with loop " << seam);
    CHECK(jump > 3 * step);       // the scene changes over the run: a plain atlas does not loop
    CHECK(seam < 0.5 * jump);     // the loop closes most of the jump ...
    CHECK(seam < 2.0 * step);     // ... to about one step between frames
    const nlohmann::json j = read_json(dir / "loop.json");
    CHECK(j["loop"]["overlap"] == 4);
    CHECK(j["frames"]["simulated"] == 12);
}

TEST_CASE("cli: bake --motion writes a motion atlas with its encoding and scale in the sidecar", "[cli][bake]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kMixed, "mixed.json");
    const Outcome o = run_cli({"bake", scene.string(), "--atlas", "2x1", "--start", "2", "--motion", "--out", "fx.png"}, dir);
    REPORT(o);
    REQUIRE(o.rc == 0);
    const Rgba motion = read_png(dir / "fx_motion.png");
    REQUIRE(motion.width == 64);
    REQUIRE(motion.height == 24);
    const nlohmann::json j = read_json(dir / "fx.json");
    REQUIRE(j["motion"].is_object());
    CHECK(j["motion"]["atlas"] == "fx_motion.png");
    CHECK(j["motion"]["source"] == "particles over grid");
    const double scale = j["motion"]["scale"], largest = j["motion"]["max_displacement"];
    CHECK(largest > 0);
    CHECK(scale * largest == Approx(0.5));   // the default scale uses the whole range
    CHECK(j["motion"]["encoding"].get<std::string>().find("R = 0.5 + scale * du") != std::string::npos);
    // The largest displacement reaches 0 or 255 somewhere; the smoke rises (G below 128: v down).
    int extreme = 0, rising = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 64; ++x) {
            const std::uint8_t* p = motion.at(x, y);
            extreme += p[0] <= 1 || p[0] >= 254 || p[1] <= 1 || p[1] >= 254;
            rising += p[1] < 120;
            CHECK(int(p[2]) == 0);
            CHECK(int(p[3]) == 255);
        }
    CHECK(extreme > 0);
    CHECK(rising > 0);
}

TEST_CASE("cli: --vtk writes VTK XML that reads back equal to the .npy dumps (meshio for .vtu)", "[cli][vtk]") {
    TempDir dir;
    const fs::path scene = write_scene(dir, kMixed, "mixed.json");
    const std::string check = std::string(SLOSH_SOURCE_DIR) + "/tests/cli/vtk_roundtrip.py";
    for (const std::string format : {"xml", "vtu"}) {
        INFO("--vtk-format " << format);
        const Outcome run = run_cli({"run", scene.string(), "--frames", "2", "--size", "16x12", "--out", "frames_" + format,
                                     "--dump", "raw_" + format, "--vtk", "vtk_" + format, "--vtk-format", format},
                                    dir);
        REPORT(run);
        REQUIRE(run.rc == 0);
        const std::string ext_grid = format == "vtu" ? ".vtu" : ".vti", ext_particles = format == "vtu" ? ".vtu" : ".vtp";
        CHECK(file_names(dir / ("vtk_" + format)) ==
              std::set<std::string>{"grid.pvd", "particles.pvd", "grid_00000" + ext_grid, "grid_00001" + ext_grid,
                                    "particles_00000" + ext_particles, "particles_00001" + ext_particles});
        const Outcome read = run_program(SLOSH_PYTHON, {check, (dir / ("vtk_" + format)).string(), format,
                                                        (dir / ("raw_" + format)).string(), "2"},
                                         dir);
        REPORT(read);
        CHECK(read.rc == 0);
        CHECK(read.out.find("frame 1") != std::string::npos);
    }
}
