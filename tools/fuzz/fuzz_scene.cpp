// libFuzzer harness for the scene parser (tools/fuzz/README.md). Each input is tried three
// ways: as a scene file, as --set overrides (one per line) on a fixed scene, and as a sweep
// file. Besides the sanitizers' own checks (ASan, UBSan) it aborts when an invariant breaks:
// - every message is one short line a terminal can show (no control characters, <= 420 bytes);
// - a scene that parses also passes validate(), and to_json() of it reads back to itself.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "slosh/scene.hpp"

namespace {

constexpr std::size_t kMaxMessage = 420;   // kMessageChars and the "…" of a cut

[[noreturn]] void broken(const char* what, const std::string& detail) {
    std::fprintf(stderr, "invariant broken: %s\n%.2000s\n", what, detail.c_str());
    std::abort();
}

void check_message(const std::string& m) {
    if (m.empty()) broken("empty message", m);
    if (m.size() > kMaxMessage) broken("message too long", m);
    for (const char c : m) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7F) broken("control character in message", m);
    }
}

void check_scene(const slosh::Result<slosh::SceneConfig>& r) {
    if (!r) {
        check_message(r.error());
        return;
    }
    const slosh::Result<bool> v = slosh::validate(*r);
    if (!v) broken("parsed but does not validate", v.error());
    for (const std::string& w : slosh::scene_warnings(*r)) check_message(w);
    const std::string text = slosh::to_json(*r);
    const auto back = slosh::parse_scene(text, "round.json");
    if (!back) broken("to_json does not read back", back.error() + "\n" + text);
    if (slosh::to_json(*back) != text) broken("to_json is not a fixed point", text);
}

// A small valid scene with both systems, for the overrides.
const std::string kBase = R"({
  "time": {"frames": 10},
  "grid": {"size": [32, 32], "layers": [{"name": "smoke"}],
           "emitters": [{"position": [0.5, 0.1], "radius": 0.05, "layer": "smoke", "rate": 1, "force": [0, 2]}]},
  "particles": {"h": 0.05, "capacity": 2000, "fluids": [{"name": "water", "viscosity": 3}],
                "blocks": [{"min": [0, 0], "max": [0.3, 0.2]}], "hoses": [{"position": [0.1, 0.9], "rate": 40}],
                "bursts": [{"position": [0.5, 0.5], "count": 50}]}
})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);

    check_scene(slosh::parse_scene(text, "fuzz.json"));

    std::vector<std::string> overrides;
    for (std::size_t start = 0; start < text.size() && overrides.size() < 8;) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        overrides.emplace_back(text.substr(start, end - start));
        start = end + 1;
    }
    check_scene(slosh::parse_scene(kBase, "base.json", overrides));

    const auto sweep = slosh::parse_sweep(text, "sweep.json");
    if (!sweep) check_message(sweep.error());
    return 0;
}
