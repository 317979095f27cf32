#pragma once
// Text for messages: numbers as a person writes them, input echoed escaped and shortened,
// key paths, and the one error value every scene rule throws (docs/scenes.md "Errors").
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

namespace slosh::scene {

// Echoed values and keys are cut to this many characters (then "…").
inline constexpr std::size_t kEchoChars = 60;
// A whole message is cut to this many characters.
inline constexpr std::size_t kMessageChars = 400;

// Whole numbers in full ("4194304", not "4.1943e+06"), others to 6 significant digits;
// "nan", "inf" and "-inf" for the non-finite.
std::string format_number(double v);
std::string format_vec2(glm::vec2 v);    // "[0.2,0.4]", as a JSON array is echoed
std::string format_dvec2(glm::dvec2 v);  // the same for a double pair (not rounded to float)
std::string format_pair(glm::vec2 v);    // "[2, 1]": a size the scene derives (an extent)
std::string domain_text(glm::vec2 size);  // "[0, 1] x [0, 0.5]"

// `text` with every byte a terminal could act on escaped: control characters as \n, \t,
// \r or \xHH, bytes that are not valid UTF-8 as \xHH, and the C1 controls, bidirectional
// overrides and line separators as \u{...}. Backslashes are kept (the escapes stay readable).
// `quote` also escapes '"' and wraps the result in quotes (a JSON string as echoed).
std::string escape(std::string_view text, bool quote = false);
// True when `text` is valid UTF-8 (what a JSON string holds).
bool valid_utf8(std::string_view text);
// `text` cut to at most `max` bytes on a UTF-8 boundary, then "…" when cut.
std::string clip(std::string text, std::size_t max = kEchoChars);
// `text` cut from the front (for file paths, whose end says most): "…" + the last `max` bytes.
std::string clip_front(std::string text, std::size_t max);

// A key path in a document: "grid.layers[1].diffusion"; each key escaped and clipped.
class KeyPath {
public:
    struct Segment {
        std::string key;       // when !is_index
        std::size_t index = 0;
        bool is_index = false;
    };

    KeyPath() = default;
    KeyPath key(std::string_view k) const;
    KeyPath index(std::size_t i) const;
    // In place, for building a long path in linear time.
    void push_key(std::string_view k) { segments_.push_back({std::string(k), 0, false}); }
    void push_index(std::size_t i) { segments_.push_back({{}, i, true}); }
    bool empty() const { return segments_.empty(); }
    const std::vector<Segment>& segments() const { return segments_; }
    // True when this path is `other` or lies inside it.
    bool within(const KeyPath& other) const;
    // "(top level)" for the empty path.
    std::string str() const;

private:
    std::vector<Segment> segments_;
};

// A broken rule: the key path, what is wrong and what is allowed. Thrown by the readers and
// the checker, caught at the API's edge (parse_scene, validate) and formatted with the source.
struct SceneError {
    KeyPath path;
    std::string what, allowed;
};

// "<source>: <key.path>: <what>; allowed: <allowed>", escaped and cut to kMessageChars.
std::string format_error(std::string_view source, const SceneError& e);
// The same for messages that have no key path ("<source>: <what>; allowed: ...").
std::string format_message(std::string_view source, std::string_view what, std::string_view allowed);
// A source for messages: escaped and, when long, cut from the front.
std::string show_source(std::string_view source);

}  // namespace slosh::scene
