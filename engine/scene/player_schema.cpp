// The player's schema (docs/scenes.md "player", docs/player.md): the sponge's settings, the
// spouts that fill it, and its input timeline. The settings' ranges are the player library's
// own rules (slosh::check in engine/interact/config.cpp, one truth); the Checker routes them
// into the scene's messages, so a file, an override and a config built in code are refused
// in the same words.
#include <cmath>
#include <string>

#include "scene/schema.hpp"
#include "slosh/player.hpp"

namespace slosh::scene {

namespace {

constexpr std::size_t kMaxCurvePoints = 32;
constexpr std::size_t kMaxInputKeys = 100000;

RefSpec fluid_refs(const SceneConfig& s) {
    return {"fluid", "particles.fluids", s.particles ? names_of(s.particles->fluids) : std::vector<std::string>{}, false};
}
RefSpec layer_refs(const SceneConfig& s) {
    return {"layer", "grid.layers", s.grid ? names_of(s.grid->layers) : std::vector<std::string>{}, false};
}

template <class V, class C>
void curve_schema(V& v, std::string_view key, C& curve) {
    v.list(key, curve, kMaxCurvePoints, list_of("points {fullness, factor}", kMaxCurvePoints), [](auto& c, auto& point, std::size_t) {
        c.keys({"fullness", "factor"});
        c.number("fullness", point.fullness, kAnyNumber, Need::Required);
        c.number("factor", point.factor, kAnyNumber, Need::Required);
    });
}

// A spout: its trigger box and the fluid it gives, a particle fluid ("fluid") or a dye layer
// ("layer").
template <class V, class S>
void spout_schema(V& v, S& spout, const SceneConfig& scene) {
    v.keys({"min", "max", "fluid", "layer"});
    v.vec2("min", spout.trigger.min, "[x, y] in m", Need::Required);
    v.vec2("max", spout.trigger.max, "[x, y] in m", Need::Required);
    if constexpr (V::kChecking) {
        if (!(spout.trigger.max.x > spout.trigger.min.x && spout.trigger.max.y > spout.trigger.min.y))
            v.fail("max", v.show("max", spout.trigger.max) + " is not above min " + v.show("min", spout.trigger.min) +
                              " in both x and y",
                   "max[0] > min[0] and max[1] > min[1]");
    }
    if constexpr (V::kReading) {
        if (v.has("layer")) {
            spout.fluid.system = FluidSystem::Grid;
            v.reference("layer", spout.fluid.index, layer_refs(scene));
        } else {
            spout.fluid.system = FluidSystem::Particles;
            v.reference("fluid", spout.fluid.index, fluid_refs(scene));
        }
    } else {
        if (spout.fluid.system == FluidSystem::Grid) v.reference("layer", spout.fluid.index, layer_refs(scene));
        else v.reference("fluid", spout.fluid.index, fluid_refs(scene));
    }
    if constexpr (V::kChecking) {
        if (v.has("fluid") && v.has("layer"))
            v.fail("layer", "a spout gives one fluid, and this one names both a fluid and a layer", "\"fluid\" or \"layer\"");
    }
}

// One key of the input timeline: hold keys hold until set again; jump is pressed once.
template <class V, class K>
void input_schema(V& v, K& key) {
    v.keys({"t", "move", "jump", "crouch", "absorb", "release"});
    v.number("t", key.t, at_least(0.0), Need::Required);
    v.optional_number("move", key.move, Bounds{-1.0, 1.0, false, false});
    v.boolean("jump", key.jump);
    v.optional_boolean("crouch", key.crouch);
    v.optional_boolean("absorb", key.absorb);
    v.optional_boolean("release", key.release);
}

// "player.<key>: <what>; allowed: <allowed>" from the player library, as a failure at <key>.
[[noreturn]] void fail_with(const Checker& v, const std::string& message) {
    const std::string prefix = "player.";
    std::string rest = message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
    const std::size_t colon = rest.find(": ");
    const std::size_t allowed_at = rest.rfind("; allowed: ");
    if (colon == std::string::npos || allowed_at == std::string::npos || allowed_at < colon)
        v.fail("", rest, "the ranges of docs/player.md");
    v.fail(rest.substr(0, colon), rest.substr(colon + 2, allowed_at - colon - 2), rest.substr(allowed_at + 11));
}

}  // namespace

template <class V, class P>
void player_schema(V& v, P& p, const SceneConfig& scene) {
    v.keys({"width", "height", "crouch_height", "start", "gravity", "max_walk_speed", "walk_acceleration",
            "ground_friction", "air_control", "crouch_speed", "jump_velocity", "max_fall_speed", "max_slope_deg",
            "jump_curve", "friction_curve", "wetness_curve", "capacity", "dry_mass", "absorb_rate", "release_rate",
            "min_mass_fraction", "release_speed", "release_min_gap", "release_memory_frames", "dye_unit_mass",
            "dye_layers", "spouts", "inputs"});
    auto& c = p.config;
    for (auto [key, field] : {std::pair{"width", &c.width}, {"height", &c.height}, {"crouch_height", &c.crouch_height},
                              {"gravity", &c.gravity}, {"max_walk_speed", &c.max_walk_speed},
                              {"walk_acceleration", &c.walk_acceleration}, {"ground_friction", &c.ground_friction},
                              {"air_control", &c.air_control}, {"crouch_speed", &c.crouch_speed},
                              {"jump_velocity", &c.jump_velocity}, {"max_fall_speed", &c.max_fall_speed},
                              {"max_slope_deg", &c.max_slope_deg}, {"capacity", &c.capacity}, {"dry_mass", &c.dry_mass},
                              {"absorb_rate", &c.absorb_rate}, {"release_rate", &c.release_rate},
                              {"min_mass_fraction", &c.min_mass_fraction}, {"release_speed", &c.release_speed},
                              {"release_min_gap", &c.release_min_gap}, {"dye_unit_mass", &c.dye_unit_mass}})
        v.number(key, *field, kAnyNumber);
    v.vec2("start", c.start, "[x, y] in m, the centre of its feet");
    v.integer("release_memory_frames", c.release_memory_frames, {1, 600, {}});
    curve_schema(v, "jump_curve", c.jump_curve);
    curve_schema(v, "friction_curve", c.friction_curve);
    curve_schema(v, "wetness_curve", c.wetness_curve);
    v.references("dye_layers", c.dye_layers, layer_refs(scene), std::size_t(kMaxDyeLayers));
    v.list("spouts", p.spouts, kMaxListEntries, list_of("spouts {min, max, fluid | layer}"),
           [&](auto& sv, auto& spout, std::size_t) { spout_schema(sv, spout, scene); });
    v.list("inputs", p.inputs.keys, kMaxInputKeys, list_of("keys {t, move, jump, crouch, absorb, release}", kMaxInputKeys),
           [](auto& iv, auto& key, std::size_t) { input_schema(iv, key); });
    if constexpr (V::kChecking) {
        if (auto error = check(c)) fail_with(v, *error);
        if (auto error = check(c, level_from_scene(scene), fluid_setup_from_scene(scene))) fail_with(v, *error);
        const auto& keys = p.inputs.keys;
        for (std::size_t i = 1; i < keys.size(); ++i)
            if (keys[i].t < keys[i - 1].t) {
                const Checker item = v.child("inputs").element(i);
                item.fail("t", item.show("t", keys[i].t) + " is before the previous key's " + format_number(keys[i - 1].t),
                          "a time in seconds >= the previous key's");
            }
    }
}

template void player_schema<Reader, PlayerScene>(Reader&, PlayerScene&, const SceneConfig&);
template void player_schema<Checker, const PlayerScene>(Checker&, const PlayerScene&, const SceneConfig&);
template void player_schema<Writer, const PlayerScene>(Writer&, const PlayerScene&, const SceneConfig&);

}  // namespace slosh::scene
