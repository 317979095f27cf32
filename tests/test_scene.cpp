// Scene parsing and validation (engine/scene/scene.cpp, docs/scenes.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "slosh/scene.hpp"

using namespace slosh;

namespace {

const std::filesystem::path kScenes = std::filesystem::path(SLOSH_SOURCE_DIR) / "scenes";

std::string error_of(const std::string& json, const std::string& source = "x.json") {
    const auto r = parse_scene(json, source);
    REQUIRE_FALSE(r.ok());
    return r.error();
}

SceneConfig load(const std::string& name) {
    const auto r = load_scene(kScenes / name);
    INFO(r.error());
    REQUIRE(r.ok());
    return r.value();
}

// A scene whose grid holds `grid_body` after the size, for grid-level errors.
std::string grid_scene(const std::string& grid_body) {
    return R"({"grid": {"size": [100, 50], )" + grid_body + "}}";
}

const std::string kTwoLayers =
    R"("layers": [{"name": "water"}, {"name": "oil"}])";

}  // namespace

TEST_CASE("a valid scene parses with the right values", "[scene]") {
    const auto r = parse_scene(R"({
      "name": "test", "seed": 42,
      "time": {"dt": 0.01, "steps_per_frame": 2, "frames": 10},
      "render": {"size": [320, 200], "background": [0.1, 0.2, 0.3],
                 "obstacle_color": [1, 1, 1], "exposure": 2.5},
      "grid": {
        "size": [64, 32], "cell_size": 0.02, "viscosity": 1e-4, "solver": "rbgs",
        "diffusion_iterations": 7, "pressure_iterations": 9,
        "layers": [{"name": "water", "color": [0, 0.5, 1], "diffusion": 1e-5},
                   {"name": "oil"}],
        "obstacles": [{"type": "box", "min": [0.1, 0.1], "max": [0.2, 0.3]},
                      {"type": "circle", "center": [0.5, 0.3], "radius": 0.05}],
        "emitters": [{"position": [0.1, 0.2], "radius": 0.03, "layer": "oil", "rate": 2,
                      "force": [1, -2], "start": 0.5, "stop": 1.5}],
        "splats": [{"time": 0.25, "position": [0.6, 0.4], "radius": 0.04, "layer": 0,
                    "amount": 3, "velocity": [0.5, 0]}]
      }
    })", "test.json");
    INFO(r.error());
    REQUIRE(r.ok());
    const SceneConfig& s = r.value();
    CHECK(s.name == "test");
    CHECK(s.seed == 42);
    CHECK(s.time.dt == 0.01f);
    CHECK(s.time.steps_per_frame == 2);
    CHECK(s.time.frames == 10);
    CHECK(s.render.width == 320);
    CHECK(s.render.height == 200);
    CHECK(s.render.background == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(s.render.obstacle_color == glm::vec3(1.0f));
    CHECK(s.render.exposure == 2.5f);

    REQUIRE(s.grid);
    const GridConfig& g = *s.grid;
    CHECK(g.width == 64);
    CHECK(g.height == 32);
    CHECK(g.cell_size == 0.02f);
    CHECK(g.h() == 0.02f);
    CHECK(g.viscosity == 1e-4f);
    CHECK(g.solver == Solver::RedBlackGaussSeidel);
    CHECK(g.diffusion_iterations == 7);
    CHECK(g.pressure_iterations == 9);

    REQUIRE(g.layers.size() == 2);
    CHECK(g.layers[0].name == "water");
    CHECK(g.layers[0].color == glm::vec3(0.0f, 0.5f, 1.0f));
    CHECK(g.layers[0].diffusion == 1e-5f);
    CHECK(g.layers[1].name == "oil");
    CHECK(g.layers[1].color == glm::vec3(1.0f));
    CHECK(g.layers[1].diffusion == 0.0f);

    REQUIRE(g.obstacles.size() == 2);
    CHECK(g.obstacles[0].shape == Obstacle::Shape::Box);
    CHECK(g.obstacles[0].min == glm::vec2(0.1f, 0.1f));
    CHECK(g.obstacles[0].max == glm::vec2(0.2f, 0.3f));
    CHECK(g.obstacles[1].shape == Obstacle::Shape::Circle);
    CHECK(g.obstacles[1].center == glm::vec2(0.5f, 0.3f));
    CHECK(g.obstacles[1].radius == 0.05f);

    REQUIRE(g.emitters.size() == 1);
    const Emitter& e = g.emitters[0];
    CHECK(e.position == glm::vec2(0.1f, 0.2f));
    CHECK(e.radius == 0.03f);
    CHECK(e.layer == 1);
    CHECK(e.rate == 2.0f);
    CHECK(e.force == glm::vec2(1.0f, -2.0f));
    CHECK(e.start == 0.5f);
    CHECK(e.stop == 1.5f);

    REQUIRE(g.splats.size() == 1);
    const Splat& sp = g.splats[0];
    CHECK(sp.time == 0.25f);
    CHECK(sp.position == glm::vec2(0.6f, 0.4f));
    CHECK(sp.radius == 0.04f);
    CHECK(sp.layer == 0);
    CHECK(sp.amount == 3.0f);
    CHECK(sp.velocity == glm::vec2(0.5f, 0.0f));
    CHECK(g.has_velocity());
}

TEST_CASE("defaults are applied to keys the scene leaves out", "[scene]") {
    SECTION("an empty scene has no grid and the default time and render") {
        const auto r = parse_scene("{}", "empty.json");
        REQUIRE(r.ok());
        const SceneConfig& s = r.value();
        const SceneConfig d;
        CHECK(s.name == d.name);
        CHECK(s.seed == d.seed);
        CHECK_FALSE(s.grid);
        CHECK(s.time.dt == d.time.dt);
        CHECK(s.time.steps_per_frame == d.time.steps_per_frame);
        CHECK(s.time.frames == d.time.frames);
        CHECK(s.render.width == d.render.width);
        CHECK(s.render.height == d.render.height);
        CHECK(s.render.background == d.render.background);
        CHECK(s.render.obstacle_color == d.render.obstacle_color);
        CHECK(s.render.exposure == d.render.exposure);
    }
    SECTION("a grid with only a size, and sources with only their required keys") {
        const auto r = parse_scene(R"({"grid": {"size": [64, 32],
            "emitters": [{"position": [0.5, 0.5], "radius": 0.1}],
            "splats": [{"position": [0.5, 0.5], "radius": 0.1}]}})", "min.json");
        INFO(r.error());
        REQUIRE(r.ok());
        const GridConfig& g = *r.value().grid;
        const GridConfig d;
        CHECK(g.cell_size == 0.0f);
        CHECK(g.h() == Approx(1.0 / 32.0));
        CHECK(g.viscosity == 0.0f);
        CHECK(g.solver == Solver::Jacobi);
        CHECK(g.diffusion_iterations == d.diffusion_iterations);
        CHECK(g.pressure_iterations == d.pressure_iterations);
        CHECK(g.layers.empty());
        CHECK(g.obstacles.empty());
        const Emitter& e = g.emitters.at(0);
        CHECK(e.layer == -1);
        CHECK(e.rate == 0.0f);
        CHECK(e.force == glm::vec2(0.0f));
        CHECK(e.start == 0.0f);
        CHECK(std::isinf(e.stop));
        const Splat& s = g.splats.at(0);
        CHECK(s.time == 0.0f);
        CHECK(s.layer == -1);
        CHECK(s.amount == 0.0f);
        CHECK(s.velocity == glm::vec2(0.0f));
        CHECK_FALSE(g.has_velocity());
    }
}

// Each bad input names the file, the key path, the offending value and what is allowed.
struct BadCase {
    const char* what;
    std::string json;
    std::vector<std::string> expected;  // substrings of the message
};

TEST_CASE("bad input gives an error naming file, key path, value and allowed range", "[scene]") {
    const std::vector<BadCase> cases = {
        {"negative diffusion", grid_scene(R"("layers": [{"name": "a"}, {"name": "b", "diffusion": -0.5}])"),
         {"grid.layers[1].diffusion: -0.5 is out of range; allowed: a number >= 0"}},
        {"a string for an integer", R"({"grid": {"size": ["big", 10]}})",
         {"grid.size[0]: expected an integer, got string \"big\"", "allowed: an integer in [2, 8192]"}},
        {"a non-integer for an integer", R"({"time": {"steps_per_frame": 2.5}})",
         {"time.steps_per_frame: expected an integer, got number 2.5", "allowed: an integer in [1, 1000]"}},
        {"an unknown grid key", grid_scene(R"("foo": 1)"),
         {"grid.foo: unknown key; allowed: size, cell_size, viscosity, solver, diffusion_iterations, "
          "pressure_iterations, layers, obstacles, emitters, splats"}},
        {"an unknown top-level key", R"({"gird": {}})",
         {"gird: unknown key; allowed: name, seed, time, render, grid"}},
        {"an unknown layer key", grid_scene(R"("layers": [{"name": "a", "colour": [1, 0, 0]}])"),
         {"grid.layers[0].colour: unknown key; allowed: name, color, diffusion"}},
        {"a non-finite number", R"({"time": {"dt": 1e999}})",
         {"time.dt: 1e999 is not a finite number", "allowed: a finite number"}},
        {"a non-finite number in an array", grid_scene(R"("obstacles": [{"type": "circle", "center": [0.1, -1e999]}])"),
         {"grid.obstacles[0].center[1]: -1e999 is not a finite number", "allowed: a finite number"}},
        {"a number too large for a float", R"({"render": {"exposure": 1e300}})",
         {"render.exposure: 1e+300 does not fit a 32-bit float", "allowed: a number > 0"}},
        {"a box with min >= max", grid_scene(R"("obstacles": [{"type": "box", "min": [0.3, 0.1], "max": [0.2, 0.4]}])"),
         {"grid.obstacles[0].max: [0.2,0.4] is not above min [0.3,0.1]", "allowed: max[0] > min[0] and max[1] > min[1]"}},
        {"an unknown layer name", grid_scene(kTwoLayers + R"(, "emitters": [{"position": [0.1, 0.1], "radius": 0.1, "layer": "honey"}])"),
         {"grid.emitters[0].layer: unknown layer \"honey\"", "allowed: a layer name (water, oil) or an index in [0, 1]"}},
        {"an out-of-range layer index", grid_scene(kTwoLayers + R"(, "splats": [{"position": [0.1, 0.1], "radius": 0.1, "layer": 2}])"),
         {"grid.splats[0].layer: 2 is out of range", "allowed: a layer name (water, oil) or an index in [0, 1]"}},
        {"a layer reference without layers", grid_scene(R"("splats": [{"position": [0.1, 0.1], "radius": 0.1, "layer": 0}])"),
         {"grid.splats[0].layer: 0 is out of range", "allowed: a layer defined in grid.layers (none are defined)"}},
        {"duplicate layer names", grid_scene(R"("layers": [{"name": "water"}, {"name": "water"}])"),
         {"grid.layers[1].name: \"water\" is already the name of grid.layers[0]", "allowed: a non-empty string unique"}},
        {"too many layers", grid_scene(R"("layers": [{"name": "1"}, {"name": "2"}, {"name": "3"}, {"name": "4"},
            {"name": "5"}, {"name": "6"}, {"name": "7"}, {"name": "8"}, {"name": "9"}])"),
         {"grid.layers: 9 entries are too many", "allowed: an array of at most 8 layer objects"}},
        {"a grid over kMaxGridSide", R"({"grid": {"size": [16, 8193]}})",
         {"grid.size[1]: 8193 is out of range", "allowed: an integer in [2, 8192]"}},
        {"a grid too small", R"({"grid": {"size": [1, 8]}})",
         {"grid.size[0]: 1 is out of range", "allowed: an integer in [2, 8192]"}},
        {"a grid size of the wrong length", R"({"grid": {"size": [16, 8, 4]}})",
         {"grid.size: expected 2 entries, got 3", "allowed: [W, H] in cells, each an integer in [2, 8192]"}},
        {"a grid without a size", R"({"grid": {"viscosity": 0}})",
         {"grid.size: required key is missing", "allowed: [W, H] in cells"}},
        {"stop <= start", grid_scene(R"("emitters": [{"position": [0.1, 0.1], "radius": 0.1, "start": 2, "stop": 1}])"),
         {"grid.emitters[0].stop: 1 is out of range", "allowed: a number > 2"}},
        {"stop == start", grid_scene(R"("emitters": [{"position": [0.1, 0.1], "radius": 0.1, "start": 2, "stop": 2}])"),
         {"grid.emitters[0].stop: 2 is out of range", "allowed: a number > 2"}},
        {"dt zero", R"({"time": {"dt": 0}})", {"time.dt: 0 is out of range", "allowed: a number in (0, 1]"}},
        {"dt above 1", R"({"time": {"dt": 1.5}})", {"time.dt: 1.5 is out of range", "allowed: a number in (0, 1]"}},
        {"frames zero", R"({"time": {"frames": 0}})", {"time.frames: 0 is out of range", "allowed: an integer in [1, 100000]"}},
        {"render size too large", R"({"render": {"size": [8193, 10]}})",
         {"render.size[0]: 8193 is out of range", "allowed: an integer in [1, 8192]"}},
        {"a colour component above 1", R"({"render": {"background": [0, 1.5, 0]}})",
         {"render.background[1]: 1.5 is out of range", "allowed: a number in [0, 1]"}},
        {"a colour of the wrong type", R"({"render": {"obstacle_color": "grey"}})",
         {"render.obstacle_color: expected an array, got string \"grey\"", "allowed: [r, g, b], each a number in [0, 1]"}},
        {"exposure zero", R"({"render": {"exposure": 0}})", {"render.exposure: 0 is out of range", "allowed: a number > 0"}},
        {"negative viscosity", grid_scene(R"("viscosity": -1)"),
         {"grid.viscosity: -1 is out of range", "allowed: a number >= 0"}},
        {"zero cell size", grid_scene(R"("cell_size": 0)"), {"grid.cell_size: 0 is out of range", "allowed: a number > 0"}},
        {"an unknown solver", grid_scene(R"("solver": "sor")"),
         {"grid.solver: \"sor\" is not a known solver", "allowed: \"jacobi\" or \"rbgs\""}},
        {"zero iterations", grid_scene(R"("pressure_iterations": 0)"),
         {"grid.pressure_iterations: 0 is out of range", "allowed: an integer in [1, 10000]"}},
        {"a layer without a name", grid_scene(R"("layers": [{"diffusion": 0}])"),
         {"grid.layers[0].name: required key is missing", "allowed: a non-empty string"}},
        {"an empty layer name", grid_scene(R"("layers": [{"name": ""}])"),
         {"grid.layers[0].name: the name is empty", "allowed: a non-empty string"}},
        {"an unknown obstacle type", grid_scene(R"("obstacles": [{"type": "triangle"}])"),
         {"grid.obstacles[0].type: \"triangle\" is not a known shape", "allowed: \"box\" or \"circle\""}},
        {"a key of another shape", grid_scene(R"("obstacles": [{"type": "box", "min": [0, 0], "max": [1, 1], "radius": 1}])"),
         {"grid.obstacles[0].radius: unknown key", "allowed: type, min, max"}},
        {"an obstacle that is not an object", grid_scene(R"("obstacles": [5])"),
         {"grid.obstacles[0]: expected an object, got number 5", "allowed: an object with keys type"}},
        {"a zero circle radius", grid_scene(R"("obstacles": [{"type": "circle", "center": [0.5, 0.5], "radius": 0}])"),
         {"grid.obstacles[0].radius: 0 is out of range", "allowed: a number > 0"}},
        {"a radius that underflows to 0", grid_scene(R"("splats": [{"position": [0.5, 0.5], "radius": 1e-50}])"),
         {"grid.splats[0].radius: 1e-50 is out of range", "allowed: a number > 0"}},
        {"an emitter outside the domain", grid_scene(R"("emitters": [{"position": [2.5, 0.5], "radius": 0.1}])"),
         {"grid.emitters[0].position: [2.5,0.5] is outside the domain", "allowed: [x, y] in m, inside the domain [0, 2] x [0, 1]"}},
        {"an emitter without a radius", grid_scene(R"("emitters": [{"position": [0.5, 0.5]}])"),
         {"grid.emitters[0].radius: required key is missing", "allowed: a number > 0"}},
        {"a negative rate", grid_scene(kTwoLayers + R"(, "emitters": [{"position": [0.5, 0.5], "radius": 0.1, "layer": 0, "rate": -1}])"),
         {"grid.emitters[0].rate: -1 is out of range", "allowed: a number >= 0"}},
        {"dye without a layer", grid_scene(R"("emitters": [{"position": [0.5, 0.5], "radius": 0.1, "rate": 2}])"),
         {"grid.emitters[0].rate: 2 adds dye but no \"layer\" is given", "allowed: 0 without a \"layer\""}},
        {"a negative splat time", grid_scene(R"("splats": [{"time": -1, "position": [0.5, 0.5], "radius": 0.1}])"),
         {"grid.splats[0].time: -1 is out of range", "allowed: a number >= 0"}},
        {"a force of the wrong type", grid_scene(R"("emitters": [{"position": [0.5, 0.5], "radius": 0.1, "force": [1, null]}])"),
         {"grid.emitters[0].force[1]: expected a number, got null", "allowed: a number"}},
        {"a negative seed", R"({"seed": -3})", {"seed: -3 is out of range", "allowed: an integer in [0, 18446744073709551615]"}},
        {"a name of the wrong type", R"({"name": 7})", {"name: expected a string, got number 7", "allowed: a string"}},
        {"a top level that is not an object", "[1, 2]",
         {"(top level): expected an object, got array [1,2]", "allowed: an object with keys name, seed"}},
    };
    for (const BadCase& c : cases) {
        INFO(c.what << "\n" << c.json);
        const std::string message = error_of(c.json, "scenes/bad.json");
        INFO(message);
        CHECK(message.rfind("scenes/bad.json: ", 0) == 0);
        CHECK(message.find("; allowed: ") != std::string::npos);
        for (const std::string& part : c.expected) CHECK_THAT(message, Catch::Contains(part));
    }
}

TEST_CASE("malformed JSON reports the line and column", "[scene]") {
    CHECK(error_of("{\n  \"a\": 1,\n  \"b\": tru\n}") ==
          "x.json: line 3, column 11: syntax error while parsing value - invalid literal; "
          "last read: '\"b\": tru<U+000A>'; allowed: valid JSON (RFC 8259)");
    CHECK_THAT(error_of("{\"time\": {\"dt\": 1,}}"),
               Catch::StartsWith("x.json: line 1, column 19: syntax error while parsing object key") &&
                   Catch::EndsWith("; allowed: valid JSON (RFC 8259)"));
    CHECK_THAT(error_of(""), Catch::StartsWith("x.json: line 1, column 1: ") &&
                                 Catch::Contains("unexpected end of input"));
    CHECK_THAT(error_of("// comment\n{}"), Catch::StartsWith("x.json: line 1, column 1: "));
}

TEST_CASE("load_scene reports a file it cannot read", "[scene]") {
    const std::filesystem::path missing = kScenes / "no_such_scene.json";
    const auto r = load_scene(missing);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error() == missing.string() +
                           ": cannot read the file (No such file or directory); allowed: a readable JSON scene file");

    const auto dir = load_scene(kScenes);
    REQUIRE_FALSE(dir.ok());
    CHECK_THAT(dir.error(), Catch::StartsWith(kScenes.string() + ": cannot read the file (") &&
                                Catch::EndsWith("); allowed: a readable JSON scene file"));
}

TEST_CASE("every scene in scenes/ parses", "[scene]") {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
        if (entry.path().extension() != ".json") continue;
        INFO(entry.path().string());
        const auto r = load_scene(entry.path());
        INFO(r.error());
        CHECK(r.ok());
        CHECK(r->grid);
        CHECK(r->grid->width <= 256);
        CHECK(r->grid->height <= 256);
        ++count;
    }
    CHECK(count >= 5);
    CHECK(load("many_layers.json").grid->layers.size() == std::size_t(kMaxDyeLayers));
}

TEST_CASE("default_scene() matches scenes/default.json", "[scene]") {
    const SceneConfig code = default_scene();
    const SceneConfig file = load("default.json");
    CHECK(code.name == file.name);
    CHECK(code.seed == file.seed);
    CHECK(code.time.dt == Approx(file.time.dt));
    CHECK(code.time.steps_per_frame == file.time.steps_per_frame);
    CHECK(code.time.frames == file.time.frames);
    CHECK(code.render.width == file.render.width);
    CHECK(code.render.height == file.render.height);
    CHECK(code.render.background == file.render.background);
    CHECK(code.render.obstacle_color == file.render.obstacle_color);
    CHECK(code.render.exposure == file.render.exposure);

    REQUIRE(code.grid);
    REQUIRE(file.grid);
    const GridConfig &a = *code.grid, &b = *file.grid;
    CHECK(a.width == b.width);
    CHECK(a.height == b.height);
    CHECK(a.h() == b.h());
    CHECK(a.viscosity == b.viscosity);
    CHECK(a.solver == b.solver);
    CHECK(a.diffusion_iterations == b.diffusion_iterations);
    CHECK(a.pressure_iterations == b.pressure_iterations);

    REQUIRE(a.layers.size() == b.layers.size());
    for (std::size_t k = 0; k < a.layers.size(); ++k) {
        INFO("layer " << k);
        CHECK(a.layers[k].name == b.layers[k].name);
        CHECK(a.layers[k].color == b.layers[k].color);
        CHECK(a.layers[k].diffusion == b.layers[k].diffusion);
    }
    REQUIRE(a.obstacles.size() == b.obstacles.size());
    for (std::size_t k = 0; k < a.obstacles.size(); ++k) {
        INFO("obstacle " << k);
        CHECK(a.obstacles[k].shape == b.obstacles[k].shape);
        CHECK(a.obstacles[k].min == b.obstacles[k].min);
        CHECK(a.obstacles[k].max == b.obstacles[k].max);
        CHECK(a.obstacles[k].center == b.obstacles[k].center);
        CHECK(a.obstacles[k].radius == b.obstacles[k].radius);
    }
    REQUIRE(a.emitters.size() == b.emitters.size());
    for (std::size_t k = 0; k < a.emitters.size(); ++k) {
        INFO("emitter " << k);
        CHECK(a.emitters[k].position == b.emitters[k].position);
        CHECK(a.emitters[k].radius == b.emitters[k].radius);
        CHECK(a.emitters[k].layer == b.emitters[k].layer);
        CHECK(a.emitters[k].rate == b.emitters[k].rate);
        CHECK(a.emitters[k].force == b.emitters[k].force);
        CHECK(a.emitters[k].start == b.emitters[k].start);
        CHECK(a.emitters[k].stop == b.emitters[k].stop);
    }
    REQUIRE(a.splats.size() == b.splats.size());
    for (std::size_t k = 0; k < a.splats.size(); ++k) {
        INFO("splat " << k);
        CHECK(a.splats[k].time == b.splats[k].time);
        CHECK(a.splats[k].position == b.splats[k].position);
        CHECK(a.splats[k].radius == b.splats[k].radius);
        CHECK(a.splats[k].layer == b.splats[k].layer);
        CHECK(a.splats[k].amount == b.splats[k].amount);
        CHECK(a.splats[k].velocity == b.splats[k].velocity);
    }
}

TEST_CASE("the default scene is what the brief asks for", "[scene]") {
    const SceneConfig s = default_scene();
    REQUIRE(s.grid);
    const GridConfig& g = *s.grid;
    CHECK(g.width == 256);
    CHECK(g.height == 256);
    CHECK(g.layers.size() == 4);
    CHECK(g.obstacles.size() >= 2);
    CHECK(g.obstacles.size() <= 4);
    CHECK(g.emitters.size() >= 2);
    CHECK_FALSE(g.splats.empty());
    for (const DyeLayer& l : g.layers) {
        CHECK(l.diffusion >= 1e-6f);
        CHECK(l.diffusion <= 1e-5f);
    }
    // Sources sit inside the 1 m x 1 m domain.
    for (const Emitter& e : g.emitters) {
        CHECK(e.position.x >= 0.0f);
        CHECK(e.position.x <= 1.0f);
        CHECK(e.position.y >= 0.0f);
        CHECK(e.position.y <= 1.0f);
    }
}

TEST_CASE("has_velocity() is true exactly when a force or splat velocity exists", "[scene]") {
    CHECK_FALSE(load("diffusion_only.json").grid->has_velocity());
    CHECK(load("default.json").grid->has_velocity());
    CHECK(default_scene().grid->has_velocity());

    GridConfig g;
    g.viscosity = 1.0f;  // viscosity alone moves nothing
    g.emitters.push_back(Emitter{});
    g.splats.push_back(Splat{});
    CHECK_FALSE(g.has_velocity());
    g.splats[0].velocity = {0.0f, -0.1f};
    CHECK(g.has_velocity());
    g.splats[0].velocity = {0.0f, 0.0f};
    g.emitters[0].force = {0.2f, 0.0f};
    CHECK(g.has_velocity());
}
