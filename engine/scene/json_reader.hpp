#pragma once
// The JSON side of scene reading: the document's limits (size, nesting, NUL bytes), the
// malformed-JSON locator, values echoed as the file spells them, ranges, and the Reader —
// the schema visitor that reads a document's types into a SceneConfig (scene/schema.hpp).
// Value rules are not checked here: the Checker (scene/checker.hpp) checks them on the
// config, for a file and for a config built in code alike.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/text.hpp"
#include "slosh/scene.hpp"

namespace slosh::scene {

using nlohmann::json;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- The document --------------------------------------------------------------------

// Parses `text` as one JSON document after checking the limits a scene file must keep:
// at most kMaxSceneBytes, no NUL byte, arrays and objects nested at most kMaxJsonDepth
// deep (checked in one linear pass before the parser, whose printer recurses). On failure
// returns the one-line message ("<source>: line L, column C: ...; allowed: ...").
struct Document {
    json value;
    std::string error;   // empty on success
};
Document parse_document(std::string_view text, std::string_view source);

// What is wrong with text that is not a document: where (a key path for a number out of
// double's range, else "line L, column C: " in `what`), what and what is allowed.
struct DocumentError {
    std::optional<KeyPath> path;
    std::string what, allowed;
};
// Parses `text` into `out` under the same limits; the problem when it is not one document.
std::optional<DocumentError> read_document(std::string_view text, json& out);

// ---- Values as the file spells them --------------------------------------------------

// The value as compact JSON, escaped and cut to kEchoChars ("[0.2,0.4]", "\"big\"").
std::string show(const json& v);
// "number 5", "string \"big\"", "null": for "expected ..., got ...".
std::string describe(const json& v);

// ---- Ranges ----------------------------------------------------------------------------

// An interval of allowed numbers; either end may be open, the upper one absent.
struct Bounds {
    double lo = -kInf, hi = kInf;
    bool lo_open = false, hi_open = false;
    bool infinite_ok = false;   // +infinity allowed (an end time "forever"; never in a file)
    std::string note;           // appended to the description, e.g. " (min(domain) / 4)"

    bool contains(double v) const {
        if (std::isnan(v)) return false;
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    // "a number", "a number >= 0", "a number in (0, 1]" (+ note).
    std::string describe(std::string_view noun = "a number") const;
};

inline const Bounds kAnyNumber{};
inline const Bounds kUnit{0.0, 1.0};
inline Bounds at_least(double lo) { return {lo, kInf, false, false}; }
inline Bounds above(double lo) { return {lo, kInf, true, false}; }

// Integers in [lo, hi]; `allowed` replaces the description when given.
struct IntRange {
    long long lo, hi;
    std::string allowed;
    std::string describe() const;
};

enum class Need { Optional, Required };

// "\"jacobi\" or \"rbgs\"", "\"linear\", \"clamped\" or \"tait\"": the names a choice allows.
template <class E>
std::string choice_text(std::initializer_list<std::pair<std::string_view, E>> names) {
    std::string out;
    std::size_t k = 0;
    for (const auto& [n, e] : names) {
        if (k > 0) out.append(k + 1 == names.size() ? " or " : ", ");
        out.append("\"").append(n).append("\"");
        ++k;
    }
    return out;
}

// A name-or-index reference to a layer or a fluid (the generic reader of both).
struct RefSpec {
    std::string_view noun;        // "layer", "fluid"
    std::string_view list;        // "grid.layers": where they are defined
    std::vector<std::string> names;
    bool none_ok;                 // -1 (no reference) allowed when the key is absent
    std::string allowed() const;  // "a layer name (water, oil) or an index in [0, 1]"
};

// ---- The Reader -------------------------------------------------------------------------

// A schema visitor over one JSON object (or a missing one): each call reads one key's value
// into a config field, checking its type and form only (an integer literal, a 32-bit float,
// an array of two numbers, a known name). Ranges and cross-field rules are left to the
// Checker; the Bounds passed here only word the "allowed" part of a type error.
class Reader {
public:
    static constexpr bool kChecking = false;
    static constexpr bool kReading = true;

    explicit Reader(const json* node, KeyPath path = {}) : node_(node), path_(std::move(path)) {}

    const KeyPath& path() const { return path_; }
    bool has(std::string_view key) const { return node_ && node_->is_object() && node_->contains(key); }

    // An object whose keys are all in `allowed`.
    void keys(std::initializer_list<std::string_view> allowed) const;

    void number(std::string_view key, float& out, const Bounds& b, Need need = Need::Optional) const;
    // A double (the player's settings): any JSON number; finiteness and range are the Checker's.
    void number(std::string_view key, double& out, const Bounds& b, Need need = Need::Optional) const;
    void optional_number(std::string_view key, std::optional<double>& out, const Bounds& b) const;
    void optional_boolean(std::string_view key, std::optional<bool>& out) const;
    void integer(std::string_view key, int& out, const IntRange& r, Need need = Need::Optional) const;
    void uint64(std::string_view key, std::uint64_t& out) const;
    void boolean(std::string_view key, bool& out) const;
    void text(std::string_view key, std::string& out, const std::string& allowed, Need need = Need::Optional) const;
    // Two numbers; `shape` words the allowed part ("[x, y] in m").
    void vec2(std::string_view key, glm::vec2& out, const std::string& shape, Need need = Need::Optional) const;
    void vec2(std::string_view key, glm::dvec2& out, const std::string& shape, Need need = Need::Optional) const;
    // Two numbers, `allowed` as given.
    void pair(std::string_view key, glm::vec2& out, const std::string& allowed, Need need = Need::Optional) const;
    void point(std::string_view key, glm::vec2& out, glm::vec2 domain, Need need = Need::Optional) const;
    void color(std::string_view key, glm::vec3& out) const;
    // Two integers, each in r.
    void size(std::string_view key, int& w, int& h, const IntRange& r, const std::string& shape,
              Need need = Need::Optional) const;
    void reference(std::string_view key, int& out, const RefSpec& spec) const;
    // An array of at most `max` references (names or indices), as `reference` reads one.
    void references(std::string_view key, std::vector<int>& out, const RefSpec& spec, std::size_t max) const;

    template <class E>
    void choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> names,
                std::string_view noun, Need need = Need::Optional) const {
        const std::string allowed = choice_text(names);
        const json* v = get(key, need, allowed);
        if (!v) return;
        const Reader r = at(key, *v);
        r.expect_type(v->is_string(), "a string", allowed);
        const auto& name = v->get_ref<const std::string&>();
        for (const auto& [n, e] : names) {
            if (n == name) {
                out = e;
                return;
            }
        }
        r.fail_here(show(*v) + " is not a known " + std::string(noun), allowed);
    }

    template <class T, class F>
    void object(std::string_view key, T& out, F&& schema) const {
        if (const json* v = get(key, Need::Optional, "")) {
            Reader r = at(key, *v);
            schema(r, out);
        }
    }

    template <class T, class F>
    void optional_object(std::string_view key, std::optional<T>& out, F&& schema) const {
        if (const json* v = get(key, Need::Optional, "")) {
            Reader r = at(key, *v);
            schema(r, out.emplace());
        }
    }

    // An array of at most `max` entries, each read by schema(reader, item, index).
    template <class T, class F>
    void list(std::string_view key, std::vector<T>& out, std::size_t max, const std::string& allowed, F&& schema,
              Need need = Need::Optional) const {
        const json* v = get(key, need, allowed);
        if (!v) return;
        const Reader r = at(key, *v);
        r.expect_type(v->is_array(), "an array", allowed);
        if (v->size() > max) r.fail_here(std::to_string(v->size()) + " entries are too many", allowed);
        out.clear();
        out.reserve(v->size());
        for (std::size_t i = 0; i < v->size(); ++i) {
            out.emplace_back();
            Reader item(&(*v)[i], r.path_.index(i));
            schema(item, out.back(), i);
        }
    }

    // The value this reader is at, as a string (a list of strings: a sweep's overrides).
    void value_text(std::string& out, const std::string& allowed) const;

    [[noreturn]] void fail(std::string_view key, std::string what, std::string allowed) const;

private:
    Reader at(std::string_view key, const json& v) const { return Reader(&v, path_.key(key)); }
    // The key's value; nullptr when absent and optional; fails when absent and required.
    const json* get(std::string_view key, Need need, const std::string& allowed) const;
    [[noreturn]] void fail_here(std::string what, std::string allowed) const;
    void expect_type(bool ok, std::string_view expected, const std::string& allowed) const;
    float to_float(const Bounds& b) const;
    long long to_integer(const IntRange& r) const;
    glm::vec2 to_vec2(const std::string& allowed) const;

    const json* node_;   // the object this reader is at (never null once keys() passed)
    KeyPath path_;
};

}  // namespace slosh::scene
