// Input timelines: keyframes with hold and edge semantics, and their JSON form
// (docs/player.md "Inputs").
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "interact/format.hpp"
#include "interact/timeline_json.hpp"
#include "slosh/player.hpp"

namespace slosh {

namespace {

// A key at time tk belongs to the first frame whose time is >= tk, within this many steps.
constexpr double kFrameTolerance = 1e-6;

}  // namespace

PlayerInputs inputs_at(const InputTimeline& timeline, double t, double dt) {
    PlayerInputs in;
    const double now = t + kFrameTolerance * dt;   // keys at or before this belong to frames <= t
    const double before = now - dt;                // keys at or before this belong to earlier frames
    for (const InputKey& key : timeline.keys) {
        if (key.t > now) break;
        if (key.move) in.move = *key.move;
        if (key.crouch) in.crouch = *key.crouch;
        if (key.absorb) in.absorb = *key.absorb;
        if (key.release) in.release = *key.release;
        if (key.jump && key.t > before) in.jump = true;
    }
    return in;
}

namespace interact {

namespace {

using nlohmann::json;

std::string show(const json& v) {
    std::string text = v.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

[[noreturn]] void fail(std::string_view source, const std::string& path, const std::string& what,
                       const std::string& allowed) {
    throw InputError(std::string(source) + ": " + path + ": " + what + "; allowed: " + allowed);
}

double read_number(const json& v, const std::string& path, std::string_view source, double lo, double hi,
                   const std::string& allowed) {
    if (!v.is_number()) fail(source, path, "got " + std::string(v.type_name()) + " " + show(v), allowed);
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi)) fail(source, path, show(v) + " is out of range", allowed);
    return x;
}

bool read_bool(const json& v, const std::string& path, std::string_view source) {
    if (!v.is_boolean()) fail(source, path, "got " + std::string(v.type_name()) + " " + show(v), "true or false");
    return v.get<bool>();
}

constexpr const char* kKeys = "t, move, jump, crouch, absorb, release";

InputKey read_key(const json& item, const std::string& path, std::string_view source, double previous_t) {
    if (!item.is_object())
        fail(source, path, "got " + std::string(item.type_name()) + " " + show(item), std::string("an object with keys ") + kKeys);
    for (const auto& [name, value] : item.items()) {
        if (name != "t" && name != "move" && name != "jump" && name != "crouch" && name != "absorb" && name != "release")
            fail(source, path + "." + name, "unknown key", kKeys);
    }
    InputKey key;
    const auto t = item.find("t");
    if (t == item.end()) fail(source, path + ".t", "missing", "a time in seconds >= 0");
    const std::string t_allowed = previous_t > 0.0 ? "a time in seconds >= " + format_number(previous_t) + " (the previous key's)"
                                                   : "a time in seconds >= 0";
    key.t = read_number(*t, path + ".t", source, 0.0, 1e9, "a time in seconds in [0, 1e9]");
    if (key.t < previous_t) fail(source, path + ".t", show(*t) + " is before the previous key's " + format_number(previous_t), t_allowed);
    if (const auto m = item.find("move"); m != item.end())
        key.move = read_number(*m, path + ".move", source, -1.0, 1.0, "a number in [-1, 1]");
    if (const auto j = item.find("jump"); j != item.end()) key.jump = read_bool(*j, path + ".jump", source);
    if (const auto c = item.find("crouch"); c != item.end()) key.crouch = read_bool(*c, path + ".crouch", source);
    if (const auto a = item.find("absorb"); a != item.end()) key.absorb = read_bool(*a, path + ".absorb", source);
    if (const auto r = item.find("release"); r != item.end()) key.release = read_bool(*r, path + ".release", source);
    return key;
}

}  // namespace

InputTimeline read_input_keys(const json& keys, const std::string& path, std::string_view source) {
    constexpr std::size_t kMaxKeys = 1000000;
    const std::string allowed = "an array of at most 1000000 keys {" + std::string(kKeys) + "}";
    if (!keys.is_array()) fail(source, path, "got " + std::string(keys.type_name()) + " " + show(keys), allowed);
    if (keys.size() > kMaxKeys) fail(source, path, std::to_string(keys.size()) + " keys are too many", allowed);
    InputTimeline timeline;
    double previous_t = 0.0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        timeline.keys.push_back(read_key(keys[i], path + "[" + std::to_string(i) + "]", source, previous_t));
        previous_t = timeline.keys.back().t;
    }
    return timeline;
}

}  // namespace interact

namespace {

// "line 3, column 7" of the byte a JSON parse error names.
std::string line_column(std::string_view text, std::size_t byte) {
    const std::size_t at = std::min(byte > 0 ? byte - 1 : 0, text.size());
    const std::string_view before = text.substr(0, at);
    const auto line = 1 + std::count(before.begin(), before.end(), '\n');
    const std::size_t newline = before.rfind('\n');
    const std::size_t column = at - (newline == std::string_view::npos ? 0 : newline + 1) + 1;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

Result<InputTimeline> bad_input(std::string message) {
    return Result<InputTimeline>::failure(ErrorKind::BadArgument, std::move(message));
}

}  // namespace

Result<InputTimeline> parse_input_timeline(std::string_view json_text, std::string_view source) {
    using nlohmann::json;
    json doc;
    try {
        doc = json::parse(json_text.begin(), json_text.end());
    } catch (const json::parse_error& e) {
        return bad_input(std::string(source) + ": " + line_column(json_text, e.byte) +
                         ": not valid JSON; allowed: valid JSON (RFC 8259)");
    } catch (const json::exception& e) {
        return bad_input(std::string(source) + ": not valid JSON (" + e.what() + "); allowed: valid JSON (RFC 8259)");
    }
    try {
        if (!doc.is_object())
            interact::fail(source, "(top level)", "got " + std::string(doc.type_name()), "an object with the key inputs");
        for (const auto& [name, value] : doc.items())
            if (name != "inputs") interact::fail(source, name, "unknown key", "inputs");
        const auto keys = doc.find("inputs");
        if (keys == doc.end()) interact::fail(source, "inputs", "missing", "an array of keys {t, move, jump, crouch, absorb, release}");
        return interact::read_input_keys(*keys, "inputs", source);
    } catch (const interact::InputError& e) {
        return bad_input(e.what());
    }
}

Result<InputTimeline> load_input_timeline(const std::filesystem::path& path) {
    const std::string source = path.string();
    const auto cannot_read = [&](int err) {
        return Result<InputTimeline>::failure(ErrorKind::Io, source + ": cannot read the file (" + std::strerror(err) +
                                                                 "); allowed: a readable JSON input file");
    };
    errno = 0;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(source.c_str(), "rb"), &std::fclose);
    if (!file) return cannot_read(errno);
    std::string text;
    char buffer[4096];
    while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get())) text.append(buffer, n);
    if (std::ferror(file.get())) return cannot_read(errno);  // e.g. EISDIR for a directory
    return parse_input_timeline(text, source);
}

}  // namespace slosh
