// Hostile scene input (issue 11): nothing crashes, hangs or floods the terminal, and every
// count that sizes memory or a loop is refused past its limit, naming the key, the value and
// the limit (docs/scenes.md "Limits").
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "slosh/scene.hpp"

using namespace slosh;

namespace {

// A message a terminal can show as it is: one line, short, no control characters.
void check_clean(const std::string& message) {
    INFO(message.substr(0, 600));
    CHECK(message.size() <= 420);   // kMessageChars (400) and the "…" of a cut
    const bool no_controls = std::none_of(message.begin(), message.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u < 0x20 || u == 0x7F;
    });
    CHECK(no_controls);
}

std::string refused(const std::string& text, const std::string& source = "h.json") {
    const auto start = std::chrono::steady_clock::now();
    const auto r = parse_scene(text, source);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE_FALSE(r.ok());
    CHECK(r.kind() == ErrorKind::BadScene);
    check_clean(r.error());
    // Not a benchmark (machines are shared and noisy): a bound far above the linear cost, tens
    // of milliseconds, that a quadratic path would break (an unclosed 1 MB nesting took over a
    // minute before the depth limit and the linear locator).
    CHECK(seconds < 20.0);
    return r.error();
}

std::string sph(const std::string& body, const std::string& top = "") {
    return R"({)" + top + R"("particles": {"domain": [1, 0.5], "fluids": [{"name": "water", "viscosity": 3}], )" + body +
           "}}";
}

}  // namespace

TEST_CASE("hostile: deep nesting is refused before the parser, fast", "[scene][hostile]") {
    // 1 MB unclosed: refused at the 65th bracket.
    CHECK(refused(std::string(1 << 20, '[')) ==
          "h.json: line 1, column 65: arrays and objects nested deeper than 64 levels; allowed: at most 64 levels of "
          "nesting (kMaxJsonDepth)");
    // 60 000 deep and closed, inside a scene (this segfaulted in the printer).
    CHECK_THAT(refused(R"({"grid": {"size": )" + std::string(60000, '[') + std::string(60000, ']') + "}}"),
               Catch::StartsWith("h.json: line 1, column ") && Catch::Contains("nested deeper than 64 levels"));
    CHECK_THAT(refused(std::string(100000, '{')), Catch::Contains("nested deeper than 64 levels"));
    // Brackets inside strings are not nesting; 64 levels are fine (and then a type error).
    CHECK_THAT(refused(R"({"name": ")" + std::string(1000, '[') + R"("})"), Catch::Contains("neither \"grid\""));
    CHECK_THAT(refused(R"({"grid": {"size": )" + std::string(62, '[') + std::string(62, ']') + "}}"),
               Catch::Contains("grid.size: expected 2 entries, got 1"));
}

TEST_CASE("hostile: a NUL byte anywhere is an error", "[scene][hostile]") {
    const std::string text = std::string(R"({"grid":{"size":[16,16]}})") + '\0' + "junk";
    CHECK(refused(text) == "h.json: line 1, column 26: a NUL byte; allowed: JSON text (RFC 8259) without NUL bytes");
    CHECK_THAT(refused(std::string(R"({"name": "a)") + '\0' + R"("})"), Catch::Contains("line 1, column 12: a NUL byte"));
}

TEST_CASE("hostile: huge inputs give short escaped messages", "[scene][hostile]") {
    // 1 MB of newlines: the parser's "last read" token is cut.
    CHECK_THAT(refused(std::string(1 << 20, '\n')),
               Catch::StartsWith("h.json: line 1048577, column 1: syntax error while parsing value - "
                                 "unexpected end of input"));
    // ... and before a bad token (the parser would spell each one out in its "last read").
    CHECK_THAT(refused(R"({"grid": {"size": [8, 8]},)" + std::string(1 << 20, '\n') + "x}"),
               Catch::StartsWith("h.json: line 1048577, column 1: syntax error while parsing object key - invalid literal"));
    // A 1 MB token the parser gives up at the end of: its echo is cut.
    const std::string token = refused(R"({"name": ")" + std::string(1 << 20, 'a') + R"(\q"})");
    CHECK_THAT(token, Catch::StartsWith("h.json: line 1, column 1048588: syntax error while parsing value - invalid "
                                        "string: forbidden character after backslash; last read: '\"aaaa"));
    CHECK_THAT(token, Catch::Contains("a…'; allowed: valid JSON (RFC 8259)"));
    // A 100 000-digit number, as a float and as an integer.
    CHECK_THAT(refused(R"({"time": {"dt": 1)" + std::string(100000, '0') + "}}"),
               Catch::StartsWith("h.json: time.dt: 1000000000") && Catch::Contains("… is not a finite number"));
    CHECK_THAT(refused(R"({"grid": {"size": [1)" + std::string(100000, '0') + ", 2]}}"),
               Catch::StartsWith("h.json: grid.size[0]: 10000000") && Catch::Contains("… is not a finite number"));
    // A 100 000-character key and value.
    CHECK_THAT(refused(R"({")" + std::string(100000, 'k') + R"(": 1})"),
               Catch::StartsWith("h.json: " + std::string(60, 'k') + "…: unknown key; allowed: name, seed"));
    CHECK_THAT(refused(R"({"grid": {"size": [8, 8], "solver": ")" + std::string(100000, 's') + R"("}})"),
               Catch::StartsWith("h.json: grid.solver: \"" + std::string(59, 's') + "…" + " is not a known solver"));
    // A text past kMaxSceneBytes is refused unread.
    CHECK(refused(std::string(kMaxSceneBytes + 1, ' ')) ==
          "h.json: the text is 16777217 bytes; allowed: at most 16777216 bytes (kMaxSceneBytes)");
}

TEST_CASE("hostile: a valid scene padded with 1 MB of newlines reads the same", "[scene][hostile]") {
    // Past 64 KiB of newlines outside strings the parser reads them as spaces: nothing changes.
    const std::string text = R"({"name": "tab\there", "grid": {"size": [16, 8], "layers": [{"name": "a\nb"}]}})";
    std::string padded = text;
    padded.insert(padded.find("\"grid\""), std::string(1 << 20, '\n'));
    const auto a = parse_scene(text, "p.json"), b = parse_scene(padded, "p.json");
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(to_json(*a) == to_json(*b));
    CHECK(b->name == "tab\there");
    CHECK(b->grid->layers[0].name == "a\nb");
}

TEST_CASE("hostile: a file past kMaxSceneBytes is refused after reading one byte past it", "[scene][hostile]") {
    const auto r = load_scene("/dev/zero");
    REQUIRE_FALSE(r.ok());
    CHECK(r.kind() == ErrorKind::BadScene);
    CHECK(r.error() == "/dev/zero: the file is larger than 16777216 bytes; allowed: at most 16777216 bytes (kMaxSceneBytes)");
}

TEST_CASE("hostile: control characters in keys, values and file names are escaped", "[scene][hostile]") {
    CHECK(refused("{\"grid\": {\"size\": [8, 8], \"a\\nb\\u001b[31m\": 1}}") ==
          "h.json: grid.a\\nb\\x1b[31m: unknown key; allowed: size, cell_size, viscosity, solver, diffusion_iterations, diffusion_tolerance, "
          "pressure_iterations, pressure_warm_start, pressure_tolerance, pressure_refinements, advection, velocity_advection, interpolation, "
          "backtrace, layout, velocity_step, initial_u, initial_v, layers, obstacles, emitters, splats, preset");
    CHECK_THAT(refused(R"({"grid": {"size": [8, 8], "solver": "\u001b[2J\r"}})"),
               Catch::Contains("grid.solver: \"\\x1b[2J\\r\" is not a known solver"));
    CHECK_THAT(refused(R"({"grid": {"size": [8, 8], "solver": "\u202e\u0085"}})"),
               Catch::Contains("grid.solver: \"\\u{202e}\\u{85}\" is not a known solver"));
    // Raw control bytes are not JSON; the parser's echo of them is escaped too.
    check_clean(refused("{\"name\": \"\x1b[2J\"}"));
    CHECK_THAT(refused("{}", "evil\x1b]0;title\x07.json\n"), Catch::StartsWith("evil\\x1b]0;title\\x07.json\\n: "));
    CHECK_THAT(refused("{}", "bad\xff\xfe.json"), Catch::StartsWith("bad\\xff\\xfe.json: "));
    // Long file names are cut from the front: the end says most.
    CHECK_THAT(refused("{}", std::string(1000, 'd') + "/scene.json"), Catch::StartsWith("…ddd") &&
                                                                          Catch::Contains("d/scene.json: (top level)"));
}

TEST_CASE("hostile: text that is not UTF-8 is refused wherever it comes from", "[scene][hostile]") {
    // Found by the fuzzer: a bare-word override is not checked by the JSON parser, and to_json threw.
    const std::string bad_word = "rid\xda\xff\xff\xff" "6[m";
    const auto r = parse_scene(R"({"grid": {"size": [8, 8]}})", "u.json", {"name=" + bad_word});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error() == "--set name=rid\\xda\\xff\\xff\\xff6[m: name: \"rid\\xda\\xff\\xff\\xff6[m\" is not UTF-8 text; "
                       "allowed: a string of UTF-8 text");
    check_clean(r.error());
    SceneConfig s;
    s.grid.emplace();
    s.grid->layers = {{"ok\xc3", {1, 1, 1}, 0}};
    const auto v = validate(s);
    REQUIRE_FALSE(v.ok());
    CHECK(v.error() == "scene: grid.layers[0].name: \"ok\\xc3\" is not UTF-8 text; allowed: a non-empty string unique "
                       "among the layers of UTF-8 text");
    CHECK_NOTHROW(to_json(s));
}

TEST_CASE("hostile: every derived bound is refused with the key, the value and the limit", "[scene][hostile]") {
    struct Bound {
        const char* what;
        std::string json;
        std::string expected;
    };
    const std::vector<Bound> cases = {
        {"a neighbour grid past the prefix sum", R"({"particles": {"domain": [1.6, 0.8], "h": 0.0005, "fluids": [{"name": "w", "viscosity": 3}]}})",
         "h.json: particles.h: 0.0005 makes a neighbour grid of 3200 x 1600 = 5120000 cells over the domain [1.6, 0.8]; "
         "allowed: at most 4194304 cells (kMaxNeighbourCells, ceil(w/h) x ceil(H/h)): raise h or shrink the domain"},
        {"h = 1e-6", sph(R"("h": 1e-6)"),
         "h.json: particles.h: 1e-06 is out of range; allowed: a number in [0.0001, 0.125] (0.0001 m to min(domain) / 4)"},
        {"spacing 1e-7 (hung in lattice_mass)", sph(R"("spacing": 1e-7)"),
         "h.json: particles.spacing: 1e-07 is out of range; allowed: a number in [0.004, 0.04] (h/10 to h)"},
        {"spacing 1e-30 (an infinite mass)", sph(R"("spacing": 1e-30)"),
         "h.json: particles.spacing: 1e-30 is out of range; allowed: a number in [0.004, 0.04] (h/10 to h)"},
        {"a grid cell of 1e38 m", R"({"grid": {"size": [16, 16], "cell_size": 1e38}})",
         "h.json: grid.cell_size: 1e+38 makes the grid inf m x inf m; allowed: a grid extent (size x cell_size) of at "
         "most 10000 m a side"},
        {"a tank of 1e30 m", R"({"particles": {"domain": [1e30, 1], "fluids": [{"name": "w"}]}})",
         "h.json: particles.domain[0]: 1e+30 is out of range; allowed: a number in [0.0004, 10000]"},
        {"a hose at rest (looped forever)", sph(R"("hoses": [{"position": [0.5, 0.4], "speed": 0}])"),
         "h.json: particles.hoses[0].speed: 0 is out of range; allowed: a number > 0"},
        {"a hose rate of 1e30", sph(R"("hoses": [{"position": [0.5, 0.4], "rate": 1e30}])"),
         "h.json: particles.hoses[0].rate: 1e+30 particles/s emit 1.66667e+28 per step of 0.0166667 s, more than "
         "capacity 16384; allowed: rate x time.dt at most capacity (16384)"},
        {"a hose width of 1e30", sph(R"("hoses": [{"position": [0.5, 0.4], "width": 1e30}])"),
         "h.json: particles.hoses[0].width: 1e+30 holds 2147483648 particles across at spacing 0.02 m, more than "
         "capacity 16384; allowed: width / spacing at most capacity (16384)"},
        {"a burst past capacity", sph(R"("capacity": 100, "bursts": [{"position": [0.5, 0.4], "count": 101}])"),
         "h.json: particles.bursts[0].count: 101 is out of range; allowed: an integer in [1, 1000000], at most capacity (100)"},
        {"bursts past kMaxBurstParticles", sph(R"("capacity": 4194304, "bursts": [)" + [] {
                std::string b;
                for (int k = 0; k < 5; ++k) b += std::string(k ? ", " : "") + R"({"position": [0.5, 0.4], "count": 1000000})";
                return b;
            }() + "]"),
         "h.json: particles.bursts: the bursts emit 5000000 particles in all; allowed: at most 4194304 burst particles "
         "per scene (kMaxBurstParticles)"},
        {"blocks past capacity", sph(R"("capacity": 100, "blocks": [{"min": [0, 0], "max": [1, 0.5]}])"),
         "h.json: particles.blocks: the blocks place 1250 particles at spacing 0.02 m, more than capacity 100; allowed: "
         "at most capacity (100) particles in all blocks together: raise capacity or spacing, or shrink the blocks"},
        {"too many steps", R"({"time": {"frames": 100000, "steps_per_frame": 1000}, "grid": {"size": [8, 8]}})",
         "h.json: time.frames: 100000 frames x 1000 steps_per_frame = 100000000 steps; allowed: at most 1000000 steps "
         "per run (frames x steps_per_frame)"},
        {"a dt the adaptive rule cannot reach", sph(R"("h": 0.02)", R"("time": {"dt": 1}, )"),
         "h.json: time.dt: 1 needs at least 1768 particle substeps per step (dt sqrt(k) / (cfl h) with k 200, h 0.02); "
         "allowed: at most 1000 substeps (kMaxSubsteps): lower dt or the stiffness, or raise h or cfl"},
        {"257 kill zones", sph(R"("kill_zones": [)" + [] {
                std::string z;
                for (int k = 0; k < 257; ++k) z += std::string(k ? ", " : "") + R"({"min": [0, 0], "max": [0.1, 0.1]})";
                return z;
            }() + "]"),
         "h.json: particles.kill_zones: 257 entries are too many; allowed: an array of at most 256 kill zone objects"},
        {"a million emitters", R"({"grid": {"size": [8, 8], "emitters": [)" + [] {
                std::string e;
                for (int k = 0; k < 100000; ++k) e += std::string(k ? "," : "") + "{}";
                return e;
            }() + "]}}",
         "h.json: grid.emitters: 100000 entries are too many; allowed: an array of at most 256 emitter objects"},
    };
    for (const Bound& c : cases) {
        INFO(c.what);
        CHECK(refused(c.json) == c.expected);
    }
    // With fixed substeps the adaptive bound does not apply.
    CHECK(parse_scene(sph(R"("h": 0.02, "substeps": 10)", R"("time": {"dt": 1}, )"), "h.json").ok());
}

TEST_CASE("hostile: a hose rate its lattice cannot hold is reported with the rate that fits", "[scene][hostile]") {
    // spacing 0.02, width 0.06: 3 slots; speed 1: rows 3 / rate apart, so 150/s fit.
    const auto at = [](const std::string& rate) {
        auto s = parse_scene(sph(R"("hoses": [{"position": [0.5, 0.4], "speed": 1, "width": 0.06, "rate": )" + rate + "}]"),
                             "hose.json");
        REQUIRE(s.ok());
        return scene_warnings(*s);
    };
    CHECK(at("150").empty());
    CHECK(at("151").empty());   // within 1 %
    const std::vector<std::string> over = at("170");
    REQUIRE(over.size() == 1);
    CHECK(over[0] == "hose.json: particles.hoses[0].rate: 170 particles/s puts its rows 0.0176 m apart, closer than "
                     "the lattice spacing 0.02 m, so the stream starts compressed; at most 150 particles/s fit "
                     "(speed x 3 across / spacing)");
    check_clean(over[0]);
}
