// Initial grid fields: the scene keys grid.initial_u / initial_v / layers[k].initial (.npy files
// in the --dump layout) and Simulation::grid_field / set_grid_field between frames.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <unistd.h>

#include "support/grid.hpp"
#include "support/simulation.hpp"
#include "geometry/solid_mask.hpp"
#include "slosh/output.hpp"
#include "slosh/simulation.hpp"

using namespace slosh;
namespace fs = std::filesystem;

namespace {

class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() / ("slosh_initial_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

// 40 x 24 with a circle, two dye layers, a force that never starts (so the velocity exists).
// Cold pressure solves (Stam's): a dump holds no pressure, so only then does a resumed run go
// on bit for bit (below).
const char* kScene = R"({"name": "initial", "grid": {"size": [40, 24], "viscosity": 1e-4, "pressure_warm_start": false,
    "layers": [{"name": "smoke", "diffusion": 1e-5}, {"name": "ink"}],
    "obstacles": [{"type": "circle", "center": [0.8, 0.5], "radius": 0.2}],
    "emitters": [{"position": [0.5, 0.5], "radius": 0.1, "force": [1, 0], "start": 1000}]},
    "time": {"dt": 0.01, "steps_per_frame": 2}})";

SceneConfig scene_from(const std::string& text, const fs::path& source) {
    auto r = parse_scene(text, source.string());
    INFO(r.error());
    REQUIRE(r.ok());
    return r.value();
}

std::vector<float> random_values(std::size_t n, std::uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(lo, hi);
    std::vector<float> v(n);
    for (float& x : v) x = d(rng);
    return v;
}

// The values with solid cells zeroed: what the engine keeps.
std::vector<float> masked(std::vector<float> v, const std::vector<std::uint8_t>& mask) {
    for (std::size_t k = 0; k < v.size(); ++k)
        if (mask[k]) v[k] = 0.0f;
    return v;
}

}  // namespace

TEST_CASE("set_grid_field and grid_field round-trip every plane exactly between frames", "[grid][initial]") {
    const SceneConfig scene = scene_from(kScene, "api.json");
    const auto sim = test::start(scene);
    const std::vector<std::uint8_t> mask = geometry::solid_mask(*scene.grid);
    const std::size_t n = mask.size();
    sim->advance(false);   // a frame in flight: the calls wait for it
    const std::vector<float> u = random_values(n, 1, -2, 2), v = random_values(n, 2, -2, 2),
                             ink = random_values(n, 3, 0, 1);
    REQUIRE(sim->set_grid_field(GridField::U, 0, u).ok());
    REQUIRE(sim->set_grid_field(GridField::V, 0, v).ok());
    REQUIRE(sim->set_grid_field(GridField::Dye, 1, ink).ok());
    CHECK(sim->grid_field(GridField::U) == masked(u, mask));
    CHECK(sim->grid_field(GridField::V) == masked(v, mask));
    CHECK(sim->grid_field(GridField::Dye, 1) == masked(ink, mask));
    // The next frame starts from them: the ink moves with the uploaded velocity.
    sim->advance(false);
    CHECK(sim->grid_field(GridField::Dye, 1) != masked(ink, mask));
    CHECK(sim->snapshot().dye[1] == sim->grid_field(GridField::Dye, 1));

    SECTION("bad planes are refused, naming what and what is allowed, and nothing changes") {
        const std::vector<float> before = sim->grid_field(GridField::U);
        const auto short_plane = sim->set_grid_field(GridField::U, 0, std::vector<float>(n - 1, 0.0f));
        REQUIRE_FALSE(short_plane.ok());
        CHECK(short_plane.kind() == ErrorKind::BadArgument);
        CHECK(short_plane.error() ==
              "set_grid_field: u: " + std::to_string(n - 1) + " values; allowed: (W+2)*(H+2) = " + std::to_string(n) +
                  " (size [40, 24] plus the border ring)");
        std::vector<float> nan_plane(n, 0.0f);
        nan_plane[42 * 3 + 5] = std::nanf("");
        const auto bad = sim->set_grid_field(GridField::U, 0, nan_plane);
        REQUIRE_FALSE(bad.ok());
        CHECK(bad.error() == "set_grid_field: u: a non-finite value at row 3, column 5; allowed: finite values");
        const auto layer = sim->set_grid_field(GridField::Dye, 2, std::vector<float>(n, 0.0f));
        REQUIRE_FALSE(layer.ok());
        CHECK(layer.error() == "set_grid_field: dye layer 2; allowed: 0..1");
        CHECK(sim->grid_field(GridField::U) == before);
        CHECK(sim->grid_field(GridField::Dye, 2).empty());
    }
    test::check_validation(*sim);
}

TEST_CASE("a --dump resumed through the initial-field keys continues the run exactly", "[grid][initial]") {
    // On both layouts: the MAC planes hold faces in the same shape (docs/scenes.md).
    const std::string layout = GENERATE(std::string(), std::string(R"("layout": "mac", )"));
    INFO("layout: " << (layout.empty() ? "collocated" : "mac"));
    std::string base = kScene;
    base.replace(base.find("\"viscosity\""), 0, layout);
    TempDir dir;
    const SceneConfig scene = scene_from(base, dir.path() / "first.json");
    const auto first = test::start(scene);
    const std::vector<std::uint8_t> mask = geometry::solid_mask(*scene.grid);
    // Something to carry: ink and a swirl, uploaded, then two frames of motion.
    REQUIRE(first->set_grid_field(GridField::Dye, 1, random_values(mask.size(), 4, 0, 1)).ok());
    REQUIRE(first->set_grid_field(GridField::U, 0, random_values(mask.size(), 5, -1, 1)).ok());
    for (int k = 0; k < 2; ++k) first->advance(false);
    const GridSnapshot at2 = first->snapshot();
    REQUIRE(dump_grid(dir.path(), "frame_00002", at2).ok());

    // The same scene from the dump (paths relative to the scene file's folder).
    std::string text = base;
    text.replace(text.find("\"viscosity\""), 0,
                 R"("initial_u": "frame_00002_u.npy", "initial_v": "frame_00002_v.npy", )");
    text.replace(text.find("{\"name\": \"smoke\""), std::string("{\"name\": \"smoke\"").size(),
                 R"({"name": "smoke", "initial": "frame_00002_dye0.npy")");
    text.replace(text.find("{\"name\": \"ink\""), std::string("{\"name\": \"ink\"").size(),
                 R"({"name": "ink", "initial": "frame_00002_dye1.npy")");
    const SceneConfig resumed_scene = scene_from(text, dir.path() / "resumed.json");
    const auto resumed = test::start(resumed_scene);
    const GridSnapshot start = resumed->snapshot();
    CHECK(start.u == at2.u);
    CHECK(start.v == at2.v);
    CHECK(start.dye == at2.dye);
    // No source depends on time here and the pressure starts from 0 each solve: a frame of the
    // resumed run is the original's next frame, bit for bit.
    first->advance(false);
    resumed->advance(false);
    const GridSnapshot a = first->snapshot(), b = resumed->snapshot();
    CHECK(a.u == b.u);
    CHECK(a.v == b.v);
    CHECK(a.dye == b.dye);
    test::check_validation(*first);
    test::check_validation(*resumed);
}

TEST_CASE("set_grid_field on the MAC layout keeps every solid face at 0", "[grid][initial][mac]") {
    std::string text = kScene;
    text.replace(text.find("\"viscosity\""), 0, R"("layout": "mac", )");
    const SceneConfig scene = scene_from(text, "mac.json");
    const auto sim = test::start(scene);
    const std::vector<std::uint8_t> mask = geometry::solid_mask(*scene.grid);
    const std::size_t n = mask.size(), S = 42;
    const std::vector<float> u = random_values(n, 1, -2, 2), v = random_values(n, 2, -2, 2);
    REQUIRE(sim->set_grid_field(GridField::U, 0, u).ok());
    REQUIRE(sim->set_grid_field(GridField::V, 0, v).ok());
    // u(i, j) is the face between cells c and c + 1, v(i, j) between c and c + S: 0 when either
    // is solid, as given otherwise.
    std::vector<float> eu = u, ev = v;
    int boundary = 0;   // faces of a fluid cell on a solid (the walls', the circle's)
    for (std::size_t c = 0; c < n; ++c) {
        if (mask[c] || c + 1 >= n || mask[c + 1]) eu[c] = 0.0f, boundary += mask[c] == 0;
        if (mask[c] || c + S >= n || mask[c + S]) ev[c] = 0.0f;
    }
    CHECK(boundary > 24);   // more than the east wall's 24 rows: the circle's faces too
    CHECK(sim->grid_field(GridField::U) == eu);
    CHECK(sim->grid_field(GridField::V) == ev);
    test::check_validation(*sim);
}

TEST_CASE("initial-field files of the wrong shape, dtype or format are refused naming file and key", "[grid][initial]") {
    TempDir dir;
    const fs::path wrong = dir.path() / "wrong.npy";
    std::vector<float> v(std::size_t(26 * 41), 0.0f);
    REQUIRE(write_npy(wrong, v.data(), {26, 41}).ok());
    const fs::path f8 = dir.path() / "double.npy";
    {
        std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (26, 42), }";
        header.append(64 - (10 + header.size() + 1) % 64, ' ');
        header += '\n';
        std::ofstream out(f8, std::ios::binary);
        out.write("\x93NUMPY\x01\x00", 8);
        const char len[2] = {char(header.size() & 0xff), char(header.size() >> 8)};
        out.write(len, 2);
        out << header << std::string(26 * 42 * 8, '\0');
    }
    const fs::path text_file = dir.path() / "notes.npy";
    std::ofstream(text_file) << "hello";
    const fs::path nan_file = dir.path() / "nan.npy";
    std::vector<float> nans(std::size_t(26 * 42), 0.0f);
    nans[42 * 2 + 7] = std::numeric_limits<float>::infinity();
    REQUIRE(write_npy(nan_file, nans.data(), {26, 42}).ok());

    const fs::path source = dir.path() / "bad.json";
    auto create_error = [&](const std::string& key_json) {
        std::string text = kScene;
        text.replace(text.find("\"viscosity\""), 0, key_json + ", ");
        const SceneConfig scene = scene_from(text, source);
        SimulationOptions o;
        o.validation = true;
        auto r = Simulation::create(scene, o);
        REQUIRE_FALSE(r.ok());
        CHECK(r.kind() == ErrorKind::BadScene);
        return r.error();
    };
    CHECK(create_error(R"("initial_u": "wrong.npy")") ==
          source.string() + ": grid.initial_u: " + wrong.string() +
              ": shape (26, 41); allowed: (H+2, W+2) = (26, 42) (size [40, 24] plus the border ring, as --dump writes it)");
    CHECK(create_error(R"("initial_v": "double.npy")") ==
          source.string() + ": grid.initial_v: " + f8.string() +
              ": not a float32 .npy array: dtype '<f8'; allowed: NumPy format 1.x or 2.x, dtype '<f4', C order");
    CHECK(create_error(R"("initial_u": "notes.npy")") ==
          source.string() + ": grid.initial_u: " + text_file.string() +
              ": not a float32 .npy array: no NumPy magic; allowed: NumPy format 1.x or 2.x, dtype '<f4', C order");
    CHECK(create_error(R"("initial_u": "missing.npy")") ==
          source.string() + ": grid.initial_u: " + (dir.path() / "missing.npy").string() + ": cannot open the .npy file");
    CHECK(create_error(R"("initial_v": "nan.npy")") ==
          source.string() + ": grid.initial_v: " + nan_file.string() +
              ": a non-finite value at row 2, column 7; allowed: finite values");
}
