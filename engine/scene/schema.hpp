#pragma once
// The scene schema, written once as templates over a visitor: the Reader reads a JSON
// document's types into a SceneConfig, the Checker checks a SceneConfig's values (rules of
// docs/scenes.md). Each key, its type, its default and its rule appear once, in the schema
// function of its section: scene_schema.cpp (top level, time, render, world obstacles),
// grid_schema.cpp, particle_schema.cpp.
//
// A schema function is called as section_schema(visitor, config): with a Reader the config
// is mutable and filled in; with a Checker it is const and checked; with a Writer (to_json)
// it is const and written out. Code that only makes
// sense when checking (rules across keys) sits under `if constexpr (V::kChecking)`.
#include <string>
#include <vector>

#include "scene/checker.hpp"
#include "scene/json_reader.hpp"
#include "scene/writer.hpp"
#include "slosh/scene.hpp"

namespace slosh::scene {

template <class V, class S>
void scene_schema(V& v, S& scene);
template <class V, class G>
void grid_schema(V& v, G& grid);
template <class V, class P>
void particles_schema(V& v, P& particles, const SceneConfig& scene);
template <class V, class P>
void player_schema(V& v, P& player, const SceneConfig& scene);
// Rules across the top level and the particles (the adaptive substeps a dt needs).
void check_particle_time(const Checker& top, const SceneConfig& scene);

// "an array of at most 256 <what>"
inline std::string list_of(std::string_view what, std::size_t max = kMaxListEntries) {
    return "an array of at most " + std::to_string(max) + " " + std::string(what);
}

// A rectangle's corners `min` and `max`, both required, max above min in x and y; inside
// the domain when `inside` is given. The one box check of obstacles, blocks and kill zones.
template <class V, class Vec>
void box_schema(V& v, Vec& min, Vec& max, const glm::vec2* inside) {
    if (inside) {
        v.point("min", min, *inside, Need::Required);
        v.point("max", max, *inside, Need::Required);
    } else {
        v.vec2("min", min, "[x, y] in m", Need::Required);
        v.vec2("max", max, "[x, y] in m", Need::Required);
    }
    if constexpr (V::kChecking) {
        if (!(max.x > min.x && max.y > min.y))
            v.fail("max", v.show("max", max) + " is not above min " + v.show("min", min) + " in both x and y",
                   "max[0] > min[0] and max[1] > min[1]");
    }
}

// Obstacles of the world, the grid or the particles: the same objects everywhere.
template <class V, class O>
void obstacle_schema(V& v, O& o) {
    // Any shape's keys first (so a non-object fails here), then the shape's own.
    v.keys({"type", "min", "max", "center", "radius"});
    v.choice("type", o.shape, {{"box", Obstacle::Shape::Box}, {"circle", Obstacle::Shape::Circle}}, "shape",
             Need::Required);
    if (o.shape == Obstacle::Shape::Box) {
        v.keys({"type", "min", "max"});
        box_schema(v, o.min, o.max, nullptr);
    } else {
        v.keys({"type", "center", "radius"});
        v.vec2("center", o.center, "[x, y] in m", Need::Required);
        v.number("radius", o.radius, above(0.0), Need::Required);
    }
}

template <class V, class L>
void obstacles_schema(V& v, L& list) {
    v.list("obstacles", list, kMaxListEntries, list_of("obstacle objects"),
           [](auto& c, auto& o, std::size_t) { obstacle_schema(c, o); });
}

// Names of a list (layers, fluids) must be non-empty and unique: checked on the list.
template <class T>
void check_names(const Checker& v, std::string_view key, const std::vector<T>& items, std::string_view what) {
    const std::string allowed = "a non-empty string unique among the " + std::string(what);
    const Checker list = v.child(key);
    for (std::size_t i = 0; i < items.size(); ++i) {
        const Checker item = list.element(i);
        if (items[i].name.empty()) item.fail("name", "the name is empty", allowed);
        for (std::size_t k = 0; k < i; ++k) {
            if (items[k].name == items[i].name)
                item.fail("name", item.show("name", escape(items[i].name, true)) + " is already the name of " +
                                      list.path().index(k).str(),
                          allowed);
        }
    }
}

template <class T>
std::vector<std::string> names_of(const std::vector<T>& items) {
    std::vector<std::string> out;
    for (const T& t : items) out.push_back(t.name);
    return out;
}

}  // namespace slosh::scene
