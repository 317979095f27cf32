// Overrides (--set KEY=VALUE) and sweep files (docs/scenes.md "Overrides", "Sweeps").
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/scene.hpp"

using namespace slosh;

namespace {

const std::filesystem::path kScenes = std::filesystem::path(SLOSH_SOURCE_DIR) / "scenes";

// A grid and a particle system in a 2 m x 1 m domain, one hose.
const std::string kBase = R"({
  "grid": {"size": [100, 50], "layers": [{"name": "smoke"}]},
  "particles": {"h": 0.04, "capacity": 3000,
                "fluids": [{"name": "water", "viscosity": 3}, {"name": "oil", "color": [1, 0.5, 0], "rest_density": 800, "viscosity": 3}],
                "blocks": [{"min": [0, 0], "max": [0.4, 0.2]}],
                "hoses": [{"position": [0.1, 0.8], "rate": 50}]}
})";

SceneConfig with(const std::vector<std::string>& overrides) {
    const auto r = parse_scene(kBase, "x.json", overrides);
    INFO(r.error());
    REQUIRE(r.ok());
    return r.value();
}

std::string error_with(const std::vector<std::string>& overrides, const std::string& text = kBase) {
    const auto r = parse_scene(text, "x.json", overrides);
    REQUIRE_FALSE(r.ok());
    CHECK(r.kind() == ErrorKind::BadScene);
    return r.error();
}

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() /
               ("slosh_overrides_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    std::filesystem::path write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name) << text;
        return path / name;
    }
};

}  // namespace

TEST_CASE("an override sets a number, an array, an element, a new key or a string", "[scene][overrides]") {
    const SceneConfig none = with({});
    CHECK(none.particles->fluids[0].viscosity == 3.0f);

    CHECK(with({"particles.fluids[0].viscosity=2"}).particles->fluids[0].viscosity == 2.0f);
    const SceneConfig big = with({"grid.size=[256,128]"});
    CHECK(big.grid->width == 256);
    CHECK(big.grid->height == 128);
    CHECK(big.particles->domain == glm::vec2(2.0f, 1.0f));   // the domain follows the grid
    CHECK(with({"grid.size[1]=100"}).grid->height == 100);
    CHECK(with({"particles.fluids[1].color[2]=0.25"}).particles->fluids[1].color.z == 0.25f);
    // New keys, in an object that exists and in one that does not.
    CHECK(with({"particles.fluids[0].surface_tension=0.5"}).particles->fluids[0].surface_tension == 0.5f);
    const SceneConfig bg = with({"render.background=[0,0,0]", "render.exposure=2"});
    CHECK(bg.render.background == glm::vec3(0.0f));
    CHECK(bg.render.exposure == 2.0f);
    // A bare word is a string; JSON strings, booleans and objects work too.
    CHECK(with({"particles.eos=tait"}).particles->eos == EquationOfState::Tait);
    CHECK(with({"name=\"a b\""}).name == "a b");
    CHECK(with({"name=dam-break_2"}).name == "dam-break_2");
    CHECK(with({"grid.pressure_warm_start=true"}).grid->pressure_warm_start);
    const SceneConfig t = with({R"(time={"dt": 0.01, "frames": 5})"});
    CHECK(t.time.dt == 0.01f);
    CHECK(t.time.frames == 5);
    // References by name resolve after the override; later overrides win.
    CHECK(with({"particles.hoses[0].fluid=oil"}).particles->hoses[0].fluid == 1);
    CHECK(with({"particles.h=0.05", "particles.h=0.03"}).particles->h == 0.03f);
    // A world obstacle list added whole.
    const SceneConfig w = with({R"(obstacles=[{"type": "circle", "center": [1, 0.5], "radius": 0.1}])"});
    REQUIRE(w.obstacles.size() == 1);
    CHECK(w.obstacles[0].radius == 0.1f);
    CHECK(w.source == "x.json");
}

TEST_CASE("an override with a bad form or a path the document cannot take names the override", "[scene][overrides]") {
    CHECK(error_with({"grid.size"}) ==
          "--set grid.size: no \"=\" between KEY and VALUE; allowed: KEY=VALUE, KEY a dotted path with [index]es "
          "such as particles.fluids[0].viscosity, VALUE JSON or a bare word");
    CHECK_THAT(error_with({"grid..size=1"}),
               Catch::StartsWith("--set grid..size=1: \"grid..size\" is not a key path (a key starts with a letter or _)"));
    CHECK_THAT(error_with({"=1"}), Catch::StartsWith("--set =1: \"\" is not a key path (it is empty)"));
    CHECK_THAT(error_with({"grid.size[x]=1"}), Catch::Contains("is not a key path (an index is [0] to [999999999])"));
    CHECK_THAT(error_with({"grid.size.=1"}), Catch::Contains("is not a key path (it ends with .)"));
    CHECK(error_with({"particles.fluids[5].viscosity=1"}) ==
          "--set particles.fluids[5].viscosity=1: particles.fluids has 2 entries, no [5]; "
          "allowed: an index of an existing array element");
    CHECK(error_with({"grid.size.x=1"}) ==
          "--set grid.size.x=1: grid.size is array [100,50], not an object; "
          "allowed: a path through objects and existing array elements");
    CHECK(error_with({"grid.layers[0].name=\"a\"", "particles.blocks[0].min[0].x=1"}) ==
          "--set particles.blocks[0].min[0].x=1: particles.blocks[0].min[0] is number 0, not an object; "
          "allowed: a path through objects and existing array elements");
    CHECK(error_with({"grid.emitters[0].radius=1"}) ==
          "--set grid.emitters[0].radius=1: grid.emitters is absent, not an array with an element [0]; "
          "allowed: an index of an existing array element");
    CHECK(error_with({"name[0]=1"}) ==
          "--set name[0]=1: name is absent, not an array with an element [0]; allowed: an index of an existing array element");
    CHECK_THAT(error_with({"grid.size=[256,"}),
               Catch::StartsWith("--set grid.size=[256,: VALUE \"[256,\" is not valid JSON: line 1, column 6: "
                                 "syntax error while parsing value") &&
                   Catch::EndsWith("; allowed: valid JSON (RFC 8259)"));
    CHECK_THAT(error_with({"time.dt=1e999"}),
               Catch::StartsWith("--set time.dt=1e999: VALUE \"1e999\" is not valid JSON: 1e999 is not a finite number"));
    CHECK_THAT(error_with({"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q=1"}), Catch::Contains("(at most 16 keys and indices)"));
    // The top level of the document must be an object to take a key.
    CHECK(error_with({"name=x"}, "[1]") ==
          "--set name=x: (top level) is array [1], not an object; allowed: a path through objects and existing array elements");
    std::vector<std::string> many(kMaxOverrides + 1, "name=x");
    CHECK(error_with(many) == "x.json: 257 --set overrides; allowed: at most 256 (kMaxOverrides)");
}

TEST_CASE("an override the file would have rejected is rejected the same way", "[scene][overrides]") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"particles.fluids[0].viscosity", "-1"},
        {"particles.h", "0.3"},
        {"particles.h", "\"big\""},
        {"particles.hoses[0].speed", "0"},
        {"particles.hoses[0].fluid", "\"milk\""},
        {"particles.spacing", "0.001"},
        {"grid.size", "[1,8]"},
        {"grid.size", "[8]"},
        {"grid.size[0]", "8193"},
        {"grid.solver", "\"sor\""},
        {"grid.layers[0].name", "\"\""},
        {"grid.foo", "1"},
        {"render", "7"},
        {"render.background", "[0,2,0]"},
        {"time.steps_per_frame", "2.5"},
        {"particles.fluids[1]", R"({"name": "water"})"},
        {"particles.blocks[0].max", "[0.4,0]"},
        {"particles.capacity", "4194305"},
        {"seed", "-3"},
    };
    for (const auto& [key, value] : cases) {
        INFO(key << "=" << value);
        // The file path: the same value written into the document.
        nlohmann::json doc = nlohmann::json::parse(kBase);
        nlohmann::json* node = &doc;
        std::string path = key;
        for (std::size_t start = 0;;) {
            const std::size_t dot = path.find('.', start);
            std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
            std::vector<std::size_t> indices;
            while (part.back() == ']') {
                const std::size_t open = part.rfind('[');
                indices.insert(indices.begin(), std::stoul(part.substr(open + 1)));
                part.resize(open);
            }
            node = &(*node)[part];
            for (const std::size_t i : indices) node = &(*node)[i];
            if (dot == std::string::npos) break;
            start = dot + 1;
        }
        *node = nlohmann::json::parse(value);
        const std::string from_file = error_with({}, doc.dump());
        REQUIRE(from_file.rfind("x.json: ", 0) == 0);
        CHECK(error_with({key + "=" + value}) == "--set " + key + "=" + value + ": " + from_file.substr(8));
    }
}

TEST_CASE("an error the override does not contain names the file and counts the overrides", "[scene][overrides]") {
    // The blocks hold 20 x 10 particles: capacity 100 is too small, but the error is at particles.blocks.
    CHECK_THAT(error_with({"particles.capacity=100"}),
               Catch::StartsWith("x.json (with 1 --set override): particles.blocks: the blocks place 200 particles"));
    // An override that replaces a whole object is the source of any error inside it.
    CHECK_THAT(error_with({R"(particles.hoses=[{"position": [5, 0.5]}])"}),
               Catch::StartsWith("--set particles.hoses=[{\"position\": [5, 0.5]}]: particles.hoses[0].position: "
                                 "[5,0.5] is outside the domain"));
}

TEST_CASE("load_scene and apply_overrides take overrides", "[scene][overrides]") {
    const auto dam = load_scene(kScenes / "dam_break.json", {"particles.h=0.03", "time.frames=10"});
    INFO(dam.error());
    REQUIRE(dam.ok());
    CHECK(dam->particles->h == 0.03f);
    CHECK(dam->time.frames == 10);
    CHECK(dam->source == (kScenes / "dam_break.json").string());

    const auto small = apply_overrides(default_scene(), {"particles.h=0.05", "render.size=[128,64]"});
    INFO(small.error());
    REQUIRE(small.ok());
    CHECK(small->particles->h == 0.05f);
    CHECK(small->render.width == 128);
    CHECK(small->player->inputs.keys.size() == default_scene().player->inputs.keys.size());
    CHECK(small->grid->layers.size() == default_scene().grid->layers.size());
    const auto bad = apply_overrides(default_scene(), {"grid.emitters[0].layer=9"});
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error(), Catch::StartsWith("--set grid.emitters[0].layer=9: grid.emitters[0].layer: 9 is out of range"));
}

TEST_CASE("a sweep file is a list of named variants, each a list of overrides", "[scene][sweep]") {
    const auto sweep = parse_sweep(R"({"variants": [
        {"name": "coarse", "set": ["grid.size=[64,32]", "particles.h=0.05"]},
        {"name": "baseline", "set": []},
        {"name": "fine_2.0", "set": ["grid.size=[200,100]"]}]})", "s.json");
    INFO(sweep.error());
    REQUIRE(sweep.ok());
    REQUIRE(sweep->size() == 3);
    CHECK((*sweep)[0].name == "coarse");
    CHECK((*sweep)[0].overrides == std::vector<std::string>{"grid.size=[64,32]", "particles.h=0.05"});
    CHECK((*sweep)[1].overrides.empty());
    CHECK((*sweep)[2].name == "fine_2.0");
}

TEST_CASE("a bad sweep file names the file, the key and what is allowed", "[scene][sweep]") {
    const auto error = [](const std::string& text) {
        const auto r = parse_sweep(text, "s.json");
        REQUIRE_FALSE(r.ok());
        CHECK(r.kind() == ErrorKind::BadScene);
        return r.error();
    };
    CHECK(error("[]") == "s.json: (top level): expected an object, got array []; allowed: an object with keys variants");
    CHECK(error("{}") == "s.json: variants: required key is missing; allowed: an array of 1 to 10000 variant objects");
    CHECK(error(R"({"variants": []})") ==
          "s.json: variants: no variants are defined; allowed: an array of 1 to 10000 variant objects");
    CHECK(error(R"({"variants": [], "base": 1})") == "s.json: base: unknown key; allowed: variants");
    CHECK(error(R"({"variants": [{"set": []}]})") ==
          "s.json: variants[0].name: required key is missing; allowed: 1 to 64 of A-Z a-z 0-9 . _ - (a folder name), "
          "not \".\" or \"..\", unique among the variants");
    CHECK_THAT(error(R"({"variants": [{"name": "a/b", "set": []}]})"),
               Catch::StartsWith("s.json: variants[0].name: \"a/b\" is not a folder name; allowed: 1 to 64 of"));
    CHECK_THAT(error(R"({"variants": [{"name": "..", "set": []}]})"), Catch::Contains("\"..\" is not a folder name"));
    CHECK_THAT(error(R"({"variants": [{"name": "a", "set": []}, {"name": "a", "set": []}]})"),
               Catch::StartsWith("s.json: variants[1].name: \"a\" is already the name of a variant"));
    CHECK(error(R"({"variants": [{"name": "a"}]})") ==
          "s.json: variants[0].set: required key is missing; allowed: an array of at most 256 \"KEY=VALUE\" strings");
    CHECK(error(R"({"variants": [{"name": "a", "set": [3]}]})") ==
          "s.json: variants[0].set[0]: expected a string, got number 3; allowed: an array of at most 256 \"KEY=VALUE\" strings");
    CHECK_THAT(error(R"({"variants": [{"name": "a", "set": ["grid.size"]}]})"),
               Catch::StartsWith("s.json: variants[0].set[0]: --set grid.size: no \"=\" between KEY and VALUE; allowed: KEY=VALUE"));
    CHECK_THAT(error(R"({"variants": [{"name": "a", "set": [], "dir": "x"}]})"),
               Catch::StartsWith("s.json: variants[0].dir: unknown key; allowed: name, set"));
}

TEST_CASE("load_sweep_runs applies every variant to the scene before any run", "[scene][sweep]") {
    const TempDir dir;
    const auto scene = dir.write("scene.json", kBase);
    const auto good = dir.write("good.json", R"({"variants": [
        {"name": "h04", "set": []}, {"name": "h03", "set": ["particles.h=0.03"]}]})");
    const auto runs = load_sweep_runs(scene, good);
    INFO(runs.error());
    REQUIRE(runs.ok());
    REQUIRE(runs->size() == 2);
    CHECK((*runs)[0].variant.name == "h04");
    CHECK((*runs)[0].scene.particles->h == 0.04f);
    CHECK((*runs)[1].scene.particles->h == 0.03f);
    CHECK((*runs)[1].scene.source == scene.string());

    const auto bad = dir.write("bad.json", R"({"variants": [
        {"name": "ok", "set": []}, {"name": "huge_h", "set": ["particles.h=0.5"]}]})");
    const auto refused = load_sweep_runs(scene, bad);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.kind() == ErrorKind::BadScene);
    CHECK(refused.error() == bad.string() + ": variants[1] (huge_h): --set particles.h=0.5: particles.h: 0.5 is out of "
                                            "range; allowed: a number in [0.0001, 0.25] (0.0001 m to min(domain) / 4)");
    const auto missing = load_sweep_runs(scene, dir.path / "none.json");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.kind() == ErrorKind::Io);
    CHECK_THAT(missing.error(), Catch::EndsWith(": cannot read the file (No such file or directory); allowed: a readable JSON sweep file"));
}
