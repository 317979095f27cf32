// The grid fluid's schema (docs/scenes.md "grid"): size, solver settings, dye layers, the
// grid's own obstacles, emitters and splats.
#include <type_traits>

#include "scene/schema.hpp"

namespace slosh::scene {

namespace {

constexpr const char* kInitialAllowed =
    "the path of a float32 .npy file of shape (H+2, W+2) as --dump writes it (relative to the scene file)";

using SchemeNames = std::initializer_list<std::pair<std::string_view, Advection>>;
using InterpolationNames = std::initializer_list<std::pair<std::string_view, Interpolation>>;
const SchemeNames kSchemes = {
    {"semi_lagrangian", Advection::SemiLagrangian}, {"maccormack", Advection::MacCormack}, {"bfecc", Advection::Bfecc}};
const InterpolationNames kInterpolations = {{"linear", Interpolation::Linear},
                                           {"monotone_cubic", Interpolation::MonotoneCubic}};

// A choice that may be unset (std::optional): written and checked only when set; read over
// `fallback` (the value it stands in for), then kept.
template <class V, class O, class E>
void optional_choice(V& v, std::string_view key, O& opt, E fallback,
                     std::initializer_list<std::pair<std::string_view, E>> names, std::string_view noun) {
    if (!opt && !v.has(key)) return;
    if constexpr (std::is_const_v<O>) {
        v.choice(key, *opt, names, noun);
    } else {
        E e = opt.value_or(fallback);
        v.choice(key, e, names, noun);
        opt = e;
    }
}

template <class V, class L, class G>
void layer_schema(V& v, L& layer, const G& g) {
    v.keys({"name", "color", "diffusion", "initial", "conserve", "advection", "interpolation"});
    v.text("name", layer.name, "a non-empty string unique among the layers", Need::Required);
    v.color("color", layer.color);
    v.number("diffusion", layer.diffusion, at_least(0.0));
    if (!layer.initial.empty() || v.has("initial"))
        v.text("initial", layer.initial, kInitialAllowed);
    v.boolean("conserve", layer.conserve);
    // The grid's scheme and interpolant unless the layer sets its own; written back only when set.
    optional_choice(v, "advection", layer.advection, g.advection, kSchemes, "advection scheme");
    optional_choice(v, "interpolation", layer.interpolation, g.interpolation, kInterpolations, "interpolation");
}

RefSpec layer_refs(const GridConfig& g) { return {"layer", "grid.layers", names_of(g.layers), true}; }

// Dye with nowhere to go is a mistake, not a silent no-op.
template <class V>
void check_dye_has_layer(const V& v, std::string_view key, float amount, int layer) {
    if constexpr (V::kChecking) {
        if (amount > 0.0f && layer < 0)
            v.fail(key, v.show(key, amount) + " adds dye but no \"layer\" is given",
                   "0 without a \"layer\", or any value >= 0 with one");
    }
}

template <class V, class E>
void emitter_schema(V& v, E& e, const GridConfig& g) {
    v.keys({"position", "radius", "layer", "rate", "force", "start", "stop"});
    // A source's centre lies in the domain [0, W h] x [0, H h].
    v.point("position", e.position, g.extent(), Need::Required);
    v.number("radius", e.radius, above(0.0), Need::Required);
    v.reference("layer", e.layer, layer_refs(g));
    v.number("rate", e.rate, at_least(0.0));
    v.vec2("force", e.force, "[fx, fy] in m/s^2");
    v.number("start", e.start, at_least(0.0));
    Bounds stop = above(e.start);
    stop.infinite_ok = true;   // forever, the default
    v.number("stop", e.stop, stop);
    check_dye_has_layer(v, "rate", e.rate, e.layer);
}

template <class V, class S>
void splat_schema(V& v, S& s, const GridConfig& g) {
    v.keys({"time", "position", "radius", "layer", "amount", "velocity"});
    v.number("time", s.time, at_least(0.0));
    v.point("position", s.position, g.extent(), Need::Required);
    v.number("radius", s.radius, above(0.0), Need::Required);
    v.reference("layer", s.layer, layer_refs(g));
    v.number("amount", s.amount, at_least(0.0));
    v.vec2("velocity", s.velocity, "[vx, vy] in m/s");
    check_dye_has_layer(v, "amount", s.amount, s.layer);
}

}  // namespace

template <class V, class G>
void grid_schema(V& v, G& g) {
    v.keys({"size", "cell_size", "viscosity", "solver", "diffusion_iterations", "diffusion_tolerance", "pressure_iterations",
            "pressure_warm_start", "pressure_tolerance", "pressure_refinements", "advection", "velocity_advection", "interpolation", "backtrace",
            "layout", "velocity_step", "initial_u", "initial_v", "layers", "obstacles", "emitters", "splats", "preset"});
    v.size("size", g.width, g.height, {2, kMaxGridSide, {}}, "[W, H] in cells", Need::Required);
    // 0 in a config means the default 1/H; a file that gives cell_size must give one > 0.
    if (g.cell_size != 0.0f || v.has("cell_size")) v.number("cell_size", g.cell_size, above(0.0));
    if constexpr (V::kChecking) {
        const glm::vec2 e = g.extent();
        if (!(double(e.x) <= kMaxExtent && double(e.y) <= kMaxExtent))
            v.fail("cell_size",
                   v.show("cell_size", g.h()) + " makes the grid " + format_number(e.x) + " m x " +
                       format_number(e.y) + " m",
                   "a grid extent (size x cell_size) of at most " + format_number(kMaxExtent) + " m a side");
    }
    v.number("viscosity", g.viscosity, at_least(0.0));
    // A preset sets the solver knobs below; the keys the file gives beside it then win. Only
    // read: a written scene spells every knob out.
    if constexpr (V::kReading) {
        GridPreset preset = GridPreset::Default;
        if (v.has("preset")) {
            v.choice("preset", preset, {{"default", GridPreset::Default}, {"stam2003", GridPreset::Stam2003}}, "grid preset");
            apply_grid_preset(g, preset);
        }
    }
    v.choice("solver", g.solver, {{"jacobi", Solver::Jacobi}, {"rbgs", Solver::RedBlackGaussSeidel}, {"multigrid", Solver::Multigrid}}, "solver");
    v.integer("diffusion_iterations", g.diffusion_iterations, {1, 10000, {}});
    // 0 (the fixed diffusion_iterations) or a bound on a solve's error in (0, 1).
    v.number("diffusion_tolerance", g.diffusion_tolerance, Bounds{0.0, 1.0, false, true});
    v.integer("pressure_iterations", g.pressure_iterations, {1, 10000, {}});
    v.boolean("pressure_warm_start", g.pressure_warm_start);
    // 0 (off) or a relative residual in (0, 1).
    v.number("pressure_tolerance", g.pressure_tolerance, Bounds{0.0, 1.0, false, true});
    // Written only when not the single solve, so that existing scenes write as before.
    if (g.pressure_refinements != 1 || v.has("pressure_refinements"))
        v.integer("pressure_refinements", g.pressure_refinements, {1, kMaxPressureRefinements, {}});
    v.choice("advection", g.advection, kSchemes, "advection scheme");
    // Read into the dye's scheme, then kept; written and checked only when set.
    optional_choice(v, "velocity_advection", g.velocity_advection, g.advection, kSchemes, "advection scheme");
    v.choice("interpolation", g.interpolation, kInterpolations, "interpolation");
    v.choice("backtrace", g.backtrace, {{"euler", Backtrace::Euler}, {"rk2", Backtrace::Rk2}}, "back-trace");
    // Written only when not Stam's collocated default, so that existing scenes write as before.
    if (g.layout != GridLayout::Collocated || v.has("layout"))
        v.choice("layout", g.layout, {{"collocated", GridLayout::Collocated}, {"mac", GridLayout::Mac}}, "grid layout");
    // Written only when not the default (the reflection), so that existing scenes write as before.
    if (g.velocity_step != GridConfig{}.velocity_step || v.has("velocity_step"))
        v.choice("velocity_step", g.velocity_step, {{"stam", VelocityStep::Stam}, {"reflection", VelocityStep::Reflection}},
                 "velocity step");
    if constexpr (V::kChecking) {
        // Increments converge only where the divergence of the gradient is the solve's
        // Laplacian (docs/kernels.md "Projection by increments").
        if (g.pressure_refinements > 1 && g.layout != GridLayout::Mac)
            v.fail("pressure_refinements",
                   v.show("pressure_refinements", std::to_string(g.pressure_refinements)) + " with \"layout\": \"collocated\"",
                   "1 with the collocated layout (its divergence of the gradient is not the compact Laplacian the "
                   "solve inverts, so increments do not shrink the divergence), or \"layout\": \"mac\"");
        if (g.pressure_refinements > 1 && g.pressure_tolerance > 0)
            v.fail("pressure_refinements",
                   v.show("pressure_refinements", std::to_string(g.pressure_refinements)) + " with \"pressure_tolerance\": " +
                       format_number(g.pressure_tolerance),
                   "1 with pressure_tolerance (the residual stop measures one solve), or pressure_tolerance 0");
    }
    // Initial velocity planes, loaded when the simulation is created (a --dump resumed).
    if (!g.initial_u.empty() || v.has("initial_u")) v.text("initial_u", g.initial_u, kInitialAllowed);
    if (!g.initial_v.empty() || v.has("initial_v")) v.text("initial_v", g.initial_v, kInitialAllowed);
    // Layers before the sources, so sources may refer to them by name.
    v.list("layers", g.layers, kMaxDyeLayers, list_of("layer objects", kMaxDyeLayers),
           [&](auto& c, auto& layer, std::size_t) { layer_schema(c, layer, g); });
    if constexpr (V::kChecking) check_names(v, "layers", g.layers, "layers");
    obstacles_schema(v, g.obstacles);
    v.list("emitters", g.emitters, kMaxListEntries, list_of("emitter objects"),
           [&](auto& c, auto& e, std::size_t) { emitter_schema(c, e, g); });
    v.list("splats", g.splats, kMaxListEntries, list_of("splat objects"),
           [&](auto& c, auto& s, std::size_t) { splat_schema(c, s, g); });
}

template void grid_schema<Reader, GridConfig>(Reader&, GridConfig&);
template void grid_schema<Checker, const GridConfig>(Checker&, const GridConfig&);

template void grid_schema<Writer, const GridConfig>(Writer&, const GridConfig&);
}  // namespace slosh::scene
