#include "scene/overrides.hpp"

#include <cctype>

namespace slosh::scene {

namespace {

constexpr std::size_t kMaxPathSegments = 16;
const std::string kOverrideForm =
    "KEY=VALUE, KEY a dotted path with [index]es such as particles.fluids[0].viscosity, VALUE JSON or a bare word";

[[noreturn]] void fail(std::string what, std::string allowed = kOverrideForm) {
    throw SceneError{KeyPath(), std::move(what), std::move(allowed)};
}

bool key_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool key_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

KeyPath parse_path(std::string_view key) {
    KeyPath path;
    std::size_t i = 0, segments = 0;
    const auto bad = [&](std::string_view why) {
        fail(clip(escape(key, true)) + " is not a key path (" + std::string(why) + ")");
    };
    if (key.empty()) bad("it is empty");
    while (i < key.size()) {
        if (!key_start(key[i])) bad("a key starts with a letter or _");
        const std::size_t start = i;
        while (i < key.size() && key_char(key[i])) ++i;
        path = path.key(key.substr(start, i - start));
        ++segments;
        while (i < key.size() && key[i] == '[') {
            const std::size_t digits = ++i;
            while (i < key.size() && std::isdigit(static_cast<unsigned char>(key[i]))) ++i;
            if (i == digits || i - digits > 9 || i >= key.size() || key[i] != ']')
                bad("an index is [0] to [999999999]");
            path = path.index(std::stoul(std::string(key.substr(digits, i - digits))));
            ++segments;
            ++i;
        }
        if (segments > kMaxPathSegments) bad("at most 16 keys and indices");
        if (i == key.size()) break;
        if (key[i] != '.') bad("keys are separated by .");
        ++i;
        if (i == key.size()) bad("it ends with .");
    }
    return path;
}

}  // namespace

std::string override_label(std::string_view text) { return "--set " + clip(escape(text), 100); }

Override parse_override(std::string_view text) {
    if (text.find('\0') != std::string_view::npos) fail("a NUL byte", "text without NUL bytes");
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) fail("no \"=\" between KEY and VALUE");
    Override o;
    o.text = std::string(text);
    o.path = parse_path(text.substr(0, eq));
    const std::string_view value = text.substr(eq + 1);
    if (auto error = read_document(value, o.value)) {
        std::size_t first = 0;
        while (first < value.size() && std::isspace(static_cast<unsigned char>(value[first]))) ++first;
        const bool json_like = first < value.size() && std::string_view("[{\"-0123456789").find(value[first]) !=
                                                            std::string_view::npos;
        if (json_like || value.size() > kMaxSceneBytes)
            fail("VALUE " + clip(escape(value, true)) + " is not valid JSON: " + error->what, error->allowed);
        o.value = std::string(value);   // a bare word
    }
    return o;
}

void apply_override(json& doc, const Override& o) {
    json* node = &doc;
    KeyPath at;
    const auto& segments = o.path.segments();
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const KeyPath::Segment& s = segments[k];
        const bool last = k + 1 == segments.size();
        if (!s.is_index) {
            if (!node->is_object())
                fail(at.str() + " is " + describe(*node) + ", not an object",
                     "a path through objects and existing array elements");
            const auto it = node->find(s.key);
            if (it == node->end()) {
                if (!last && segments[k + 1].is_index)
                    fail(at.key(s.key).str() + " is absent, not an array with an element [" +
                             std::to_string(segments[k + 1].index) + "]",
                         "an index of an existing array element");
                // A new key: the value itself, or an object to go on through.
                json& fresh = (*node)[s.key];
                fresh = last ? o.value : json::object();
                node = &fresh;
            } else {
                node = &*it;
                if (last) *node = o.value;
            }
            at = at.key(s.key);
        } else {
            if (!node->is_array())
                fail(at.str() + " is " + describe(*node) +
                         ", not an array with an element [" + std::to_string(s.index) + "]",
                     "an index of an existing array element");
            if (s.index >= node->size())
                fail(at.str() + " has " + std::to_string(node->size()) + " entries, no [" + std::to_string(s.index) +
                         "]",
                     "an index of an existing array element");
            node = &(*node)[s.index];
            if (last) *node = o.value;
            at = at.index(s.index);
        }
    }
}

}  // namespace slosh::scene
