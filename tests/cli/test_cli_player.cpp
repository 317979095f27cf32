// The command line with a player: --inputs replaces the scene's timeline, player.csv is
// written beside the frames, and a replay gives byte-identical frames and CSV.
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Dir {
    fs::path path;
    Dir() {
        char tmpl[] = "/tmp/slosh_player_cli_XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~Dir() { fs::remove_all(path); }
};

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

struct Outcome {
    int rc;
    std::string err;
};

Outcome slosh(const std::vector<std::string>& args, const Dir& dir) {
    std::string cmd = "cd '" + dir.path.string() + "' && SLOSH_VALIDATION=1 '" SLOSH_CLI "'";
    for (const std::string& a : args) cmd += " '" + a + "'";
    cmd += " 2>'" + (dir.path / "stderr.txt").string() + "' >/dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(dir.path / "stderr.txt")};
}

std::set<std::string> names(const fs::path& d) {
    std::set<std::string> out;
    if (fs::is_directory(d))
        for (const auto& e : fs::directory_iterator(d)) out.insert(e.path().filename().string());
    return out;
}

// A small level: water in a tank, a sponge that walks into it, soaks, walks out and releases.
const char* kLevel = R"({
  "name": "little level",
  "time": { "dt": 0.016666666666666666, "frames": 40 },
  "render": { "size": [64, 32] },
  "particles": {
    "domain": [0.5, 0.25], "h": 0.04, "capacity": 256,
    "fluids": [ { "name": "water", "rest_density": 1000, "stiffness": 400, "viscosity": 5 } ],
    "blocks": [ { "min": [0.0, 0.0], "max": [0.2, 0.06], "fluid": "water" } ]
  },
  "player": { "start": [0.35, 0.0], "capacity": 2, "absorb_rate": 6, "release_rate": 6,
              "inputs": [ { "t": 0, "move": -1, "absorb": true }, { "t": 0.3, "move": 1, "absorb": false },
                          { "t": 0.5, "release": true } ] }
})";

const char* kReplay = R"({"inputs": [ { "t": 0, "move": -0.5, "absorb": true }, { "t": 0.2, "jump": true },
                                      { "t": 0.45, "move": 0.8, "absorb": false, "release": true } ]})";

}  // namespace

TEST_CASE("cli: a replayed input file gives byte-identical frames and player.csv", "[cli][player]") {
    Dir dir;
    write(dir.path / "level.json", kLevel);
    write(dir.path / "replay.json", kReplay);
    auto run = [&](const std::string& out, bool replay) {
        std::vector<std::string> args{"run", "level.json", "--out", out};
        if (replay) args.insert(args.end(), {"--inputs", "replay.json"});
        const Outcome o = slosh(args, dir);
        INFO(o.err);
        REQUIRE(o.rc == 0);
    };
    run("a", true);
    run("b", true);
    run("own", false);
    std::set<std::string> expected{"player.csv"};
    for (int f = 0; f < 40; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", f);
        expected.insert(name);
    }
    // Beside them the run's log (run.csv, run.json: its wall time differs between runs).
    std::set<std::string> written = expected;
    written.insert({"run.csv", "run.json"});
    REQUIRE(names(dir.path / "a") == written);
    for (const std::string& n : expected) {
        INFO(n);
        CHECK(read(dir.path / "a" / n) == read(dir.path / "b" / n));
    }
    // The CSV: a header and one row per frame; the replay really replaced the timeline.
    const std::string csv = read(dir.path / "a" / "player.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 41);
    CHECK(csv.rfind("frame,time,x,y,", 0) == 0);
    CHECK(csv != read(dir.path / "own" / "player.csv"));
    // The sponge did soak something up in the replay: held_p0 (the 9th column) rises above 0.
    double most = 0;
    std::size_t line = csv.find('\n') + 1;
    while (line < csv.size()) {
        std::size_t at = line;
        for (int c = 0; c < 8; ++c) at = csv.find(',', at) + 1;
        most = std::max(most, std::stod(csv.substr(at, csv.find(',', at) - at)));
        line = csv.find('\n', line) + 1;
    }
    CHECK(most > 0.4);   // at least one particle's worth (rho0 s^2 = 0.4 kg)
}

TEST_CASE("cli: --inputs is refused with a clear message and nothing written", "[cli][player]") {
    Dir dir;
    write(dir.path / "level.json", kLevel);
    write(dir.path / "bad.json", R"({"inputs": [ { "t": 0, "move": 1.5 } ]})");
    write(dir.path / "noplayer.json", R"({"name": "plain", "grid": {"size": [16, 16],
        "layers": [ { "name": "ink", "color": [1, 1, 1], "diffusion": 1e-5 } ]}})");
    SECTION("a value out of range names the file, the key, the value and what is allowed") {
        const Outcome o = slosh({"run", "level.json", "--inputs", "bad.json", "--out", "o"}, dir);
        CHECK(o.rc != 0);
        CHECK(o.err.find("bad.json") != std::string::npos);
        CHECK(o.err.find("inputs[0].move: 1.5 is out of range") != std::string::npos);
        CHECK(o.err.find("allowed:") != std::string::npos);
    }
    SECTION("a missing file") {
        const Outcome o = slosh({"run", "level.json", "--inputs", "missing.json", "--out", "o"}, dir);
        CHECK(o.rc != 0);
        CHECK(o.err.find("missing.json: cannot read the file") != std::string::npos);
    }
    SECTION("a scene without a player") {
        const Outcome o = slosh({"run", "noplayer.json", "--inputs", "bad.json", "--out", "o"}, dir);
        CHECK(o.rc != 0);
        CHECK(o.err.find("has no player") != std::string::npos);
    }
    CHECK_FALSE(fs::exists(dir.path / "o"));
}

TEST_CASE("cli: player.csv counts as output: not overwritten without --overwrite", "[cli][player]") {
    Dir dir;
    write(dir.path / "level.json", kLevel);
    fs::create_directory(dir.path / "o");
    write(dir.path / "o" / "player.csv", "an older run\n");
    const Outcome o = slosh({"run", "level.json", "--frames", "2", "--out", "o"}, dir);
    CHECK(o.rc != 0);
    CHECK(o.err.find("--overwrite") != std::string::npos);
    CHECK(read(dir.path / "o" / "player.csv") == "an older run\n");
    const Outcome again = slosh({"run", "level.json", "--frames", "2", "--out", "o", "--overwrite"}, dir);
    INFO(again.err);
    CHECK(again.rc == 0);
    CHECK(std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(dir.path / "o" / "player.csv")),
                     std::istreambuf_iterator<char>(), '\n') == 3);
}

TEST_CASE("cli: the gameplay example plays the default level", "[cli][player]") {
    Dir dir;
    const fs::path example = fs::path(SLOSH_CLI).parent_path() / "slosh_gameplay";
    REQUIRE(fs::exists(example));
    const std::string cmd = "'" + example.string() + "' 40 >'" + (dir.path / "out.txt").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string out = read(dir.path / "out.txt");
    INFO(out);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(out.find("frame  30: x 0.") != std::string::npos);
    CHECK(out.find("done:") != std::string::npos);
}
