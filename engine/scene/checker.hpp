#pragma once
// The Checker: the schema visitor that checks a SceneConfig's values against the rules of
// docs/scenes.md — the one place those rules are checked, for a config built in code
// (validate) and for one just read from a file (parse_scene). When the config came from a
// document the Checker walks it alongside, so a message echoes a value as the file spells
// it ("1e-50 is out of range", not "0 is out of range") and can tell a key the file gave
// from a default ("the default 0.04 is too large ...").
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/json_reader.hpp"

namespace slosh::scene {

class Checker {
public:
    static constexpr bool kChecking = true;
    static constexpr bool kReading = false;

    // `node`: the document's value at `path`, or nullptr (a config built in code, or a key
    // the document leaves out).
    explicit Checker(const json* node, KeyPath path = {}) : node_(node), path_(std::move(path)) {}

    const KeyPath& path() const { return path_; }
    // True when the document gives this key (never for a config built in code).
    bool has(std::string_view key) const { return find(key) != nullptr; }
    // True when this object is in the document (a config read from a file).
    bool in_document() const { return node_ != nullptr; }
    Checker child(std::string_view key) const { return Checker(find(key), path_.key(key)); }
    Checker element(std::size_t i) const;

    void keys(std::initializer_list<std::string_view>) const {}

    void number(std::string_view key, float v, const Bounds& b, Need = Need::Optional) const;
    void number(std::string_view key, double v, const Bounds& b, Need = Need::Optional) const;
    void optional_number(std::string_view key, const std::optional<double>& v, const Bounds& b) const {
        if (v) number(key, *v, b);
    }
    void optional_boolean(std::string_view, const std::optional<bool>&) const {}
    void integer(std::string_view key, int v, const IntRange& r, Need = Need::Optional) const;
    void uint64(std::string_view, std::uint64_t) const {}
    void boolean(std::string_view, bool) const {}
    // Text from a file is UTF-8 (the JSON parser checks); from code or a bare-word override
    // it may not be, and could not be written as JSON (to_json).
    void text(std::string_view key, const std::string& v, const std::string& allowed, Need = Need::Optional) const {
        if (!valid_utf8(v)) fail(key, clip(escape(v, true)) + " is not UTF-8 text", allowed + " of UTF-8 text");
    }
    void vec2(std::string_view key, glm::vec2 v, const std::string& shape, Need = Need::Optional) const;
    void vec2(std::string_view key, glm::dvec2 v, const std::string& shape, Need = Need::Optional) const;
    void pair(std::string_view key, glm::vec2 v, const std::string& allowed, Need need = Need::Optional) const {
        vec2(key, v, allowed, need);
    }
    void point(std::string_view key, glm::vec2 v, glm::vec2 domain, Need = Need::Optional) const;
    void color(std::string_view key, glm::vec3 v) const;
    void size(std::string_view key, int w, int h, const IntRange& r, const std::string& shape,
              Need = Need::Optional) const;
    void reference(std::string_view key, int v, const RefSpec& spec) const;
    void references(std::string_view key, const std::vector<int>& v, const RefSpec& spec, std::size_t max) const;

    template <class E>
    void choice(std::string_view key, E v, std::initializer_list<std::pair<std::string_view, E>> names,
                std::string_view noun, Need = Need::Optional) const {
        for (const auto& [n, e] : names) {
            if (e == v) return;
        }
        fail(key, std::to_string(static_cast<long long>(v)) + " is not a known " + std::string(noun), choice_text(names));
    }

    template <class T, class F>
    void object(std::string_view key, const T& value, F&& schema) const {
        Checker c = child(key);
        schema(c, value);
    }

    template <class T, class F>
    void optional_object(std::string_view key, const std::optional<T>& value, F&& schema) const {
        if (!value) return;
        Checker c = child(key);
        schema(c, *value);
    }

    template <class T, class F>
    void list(std::string_view key, const std::vector<T>& items, std::size_t max, const std::string& allowed,
              F&& schema, Need = Need::Optional) const {
        const Checker c = child(key);
        if (items.size() > max) c.fail("", std::to_string(items.size()) + " entries are too many", allowed);
        for (std::size_t i = 0; i < items.size(); ++i) {
            Checker item = c.element(i);
            schema(item, items[i], i);
        }
    }

    // The value at `key` as the document spells it, else `fallback` (the config's value).
    std::string show(std::string_view key, const std::string& fallback) const;
    std::string show(std::string_view key, float v) const { return show(key, format_number(v)); }
    std::string show(std::string_view key, glm::vec2 v) const { return show(key, format_vec2(v)); }
    std::string show(std::string_view key, double v) const { return show(key, format_number(v)); }
    std::string show(std::string_view key, glm::dvec2 v) const { return show(key, format_dvec2(v)); }

    // Fails at `key` ("" = this object itself).
    [[noreturn]] void fail(std::string_view key, std::string what, std::string allowed) const;

private:
    const json* find(std::string_view key) const;

    const json* node_;
    KeyPath path_;
};

}  // namespace slosh::scene
