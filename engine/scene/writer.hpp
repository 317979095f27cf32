#pragma once
// The Writer: the schema visitor that writes a SceneConfig as the JSON document the Reader
// reads back to the same config (to_json). Defaults are written out; what JSON cannot say or
// a file must leave out is omitted: an end time of forever, a "no layer" reference, and
// fields whose 0 means "the default" (grid.cell_size, particles.spacing, particles.domain).
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/json_reader.hpp"

namespace slosh::scene {

// A float as the shortest decimal that reads back to the same float ("0.1", not 0.100000001).
json float_value(float v);

class Writer {
public:
    static constexpr bool kChecking = false;
    static constexpr bool kReading = false;

    explicit Writer(json& out) : out_(&out) {}

    bool has(std::string_view) const { return false; }
    void keys(std::initializer_list<std::string_view>) const {
        if (!out_->is_object()) *out_ = json::object();
    }

    void number(std::string_view key, float v, const Bounds& b, Need = Need::Optional) const {
        if (b.infinite_ok && std::isinf(v) && v > 0) return;   // forever: the default
        set(key, float_value(v));
    }
    void number(std::string_view key, double v, const Bounds&, Need = Need::Optional) const { set(key, v); }
    void optional_number(std::string_view key, const std::optional<double>& v, const Bounds&) const {
        if (v) set(key, *v);
    }
    void optional_boolean(std::string_view key, const std::optional<bool>& v) const {
        if (v) set(key, *v);
    }
    void integer(std::string_view key, int v, const IntRange&, Need = Need::Optional) const { set(key, v); }
    void uint64(std::string_view key, std::uint64_t v) const { set(key, v); }
    void boolean(std::string_view key, bool v) const { set(key, v); }
    void text(std::string_view key, const std::string& v, const std::string&, Need = Need::Optional) const { set(key, v); }
    void vec2(std::string_view key, glm::vec2 v, const std::string&, Need = Need::Optional) const {
        set(key, json::array({float_value(v.x), float_value(v.y)}));
    }
    void vec2(std::string_view key, glm::dvec2 v, const std::string&, Need = Need::Optional) const {
        set(key, json::array({v.x, v.y}));
    }
    void references(std::string_view key, const std::vector<int>& v, const RefSpec&, std::size_t) const {
        if (!v.empty()) set(key, v);
    }
    void pair(std::string_view key, glm::vec2 v, const std::string& allowed, Need need = Need::Optional) const {
        vec2(key, v, allowed, need);
    }
    void point(std::string_view key, glm::vec2 v, glm::vec2, Need need = Need::Optional) const { vec2(key, v, "", need); }
    void color(std::string_view key, glm::vec3 v) const {
        set(key, json::array({float_value(v.x), float_value(v.y), float_value(v.z)}));
    }
    void size(std::string_view key, int w, int h, const IntRange&, const std::string&, Need = Need::Optional) const {
        set(key, json::array({w, h}));
    }
    void reference(std::string_view key, int v, const RefSpec& spec) const {
        if (v == -1 && spec.none_ok) return;   // no layer: the default
        set(key, v);
    }

    template <class E>
    void choice(std::string_view key, E v, std::initializer_list<std::pair<std::string_view, E>> names, std::string_view,
                Need = Need::Optional) const {
        for (const auto& [n, e] : names) {
            if (e == v) return set(key, std::string(n));
        }
        set(key, static_cast<long long>(v));   // not a known value: the Reader will say so
    }

    template <class T, class F>
    void object(std::string_view key, const T& value, F&& schema) const {
        Writer w(slot(key));
        schema(w, value);
    }

    template <class T, class F>
    void optional_object(std::string_view key, const std::optional<T>& value, F&& schema) const {
        if (value) object(key, *value, schema);
    }

    template <class T, class F>
    void list(std::string_view key, const std::vector<T>& items, std::size_t, const std::string&, F&& schema,
              Need need = Need::Optional) const {
        if (items.empty() && need == Need::Optional) return;
        json& array = slot(key);
        array = json::array();
        for (std::size_t i = 0; i < items.size(); ++i) {
            array.push_back(json::object());
            Writer w(array.back());
            schema(w, items[i], i);
        }
    }

private:
    json& slot(std::string_view key) const { return (*out_)[std::string(key)]; }
    template <class J>
    void set(std::string_view key, J&& value) const { slot(key) = std::forward<J>(value); }

    json* out_;
};

}  // namespace slosh::scene
