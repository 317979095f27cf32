// The top level of the schema: name, seed, time, render, the world's obstacles, and which
// systems the scene has (docs/scenes.md "Top level", "time", "render").
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "scene/schema.hpp"
#include "sph/time_step.hpp"

namespace slosh::scene {

namespace {

template <class V, class T>
void time_schema(V& v, T& t) {
    v.keys({"dt", "steps_per_frame", "frames", "on_blowup", "max_halvings"});
    v.number("dt", t.dt, Bounds{0.0, 1.0, true, false});
    v.integer("steps_per_frame", t.steps_per_frame, {1, 1000, {}});
    v.integer("frames", t.frames, {1, 100000, {}});
    v.choice("on_blowup", t.on_blowup, {{"stop", BlowupPolicy::Stop}, {"halve_dt", BlowupPolicy::HalveDt}},
             "blow-up policy");
    v.integer("max_halvings", t.max_halvings, {1, kMaxTimeRefinement, {}});
    if constexpr (V::kChecking) {
        const long long steps = static_cast<long long>(t.frames) * t.steps_per_frame;
        if (steps > kMaxStepsPerRun)
            v.fail("frames",
                   v.show("frames", format_number(t.frames)) + " frames x " + std::to_string(t.steps_per_frame) +
                       " steps_per_frame = " + std::to_string(steps) + " steps",
                   "at most " + std::to_string(kMaxStepsPerRun) + " steps per run (frames x steps_per_frame)");
    }
}

template <class V, class R>
void render_schema(V& v, R& r) {
    v.keys({"size", "background", "obstacle_color", "exposure"});
    v.size("size", r.width, r.height, {1, 8192, {}}, "[width, height]");
    v.color("background", r.background);
    v.color("obstacle_color", r.obstacle_color);
    v.number("exposure", r.exposure, above(0.0));
}

}  // namespace

template <class V, class S>
void scene_schema(V& v, S& s) {
    v.keys({"name", "seed", "time", "render", "grid", "particles", "obstacles", "player"});
    v.text("name", s.name, "a string");
    v.uint64("seed", s.seed);
    v.object("time", s.time, [](auto& c, auto& t) { time_schema(c, t); });
    v.object("render", s.render, [](auto& c, auto& r) { render_schema(c, r); });
    obstacles_schema(v, s.obstacles);
    // The grid before the particles: the particle domain defaults to the grid's extent.
    v.optional_object("grid", s.grid, [](auto& c, auto& g) { grid_schema(c, g); });
    v.optional_object("particles", s.particles, [&](auto& c, auto& p) { particles_schema(c, p, s); });
    // The player last: its rules look at the fluids and the level.
    v.optional_object("player", s.player, [&](auto& c, auto& p) { player_schema(c, p, s); });
    if constexpr (V::kChecking) {
        if (!s.grid && !s.particles)
            v.fail("", "the scene has neither \"grid\" nor \"particles\"",
                   "an object with a \"grid\" object, a \"particles\" object, or both");
        check_particle_time(v, s);
    }
}

// With adaptive substeps each solver's step rule at rest asks for a number of substeps per
// step (docs/stability.md "Step rules"); faster flow and forces only ask for more. Past
// kMaxSubsteps the engine would cap the count and run unstable, so such a dt is refused here.
//   muller:       dt sqrt(k_max) / (cfl h)  (the CFL rule at rest, docs/kernels.md "Time step")
//   wcsph, dfsph: dt / solver_dt(...) with lower bounds of what the engine measures when it
//                 builds the scene: the fastest hose, burst or block as the speed, the deepest
//                 block's own extent along gravity as the depth (and as the fill height of
//                 wcsph's c0 = 10 sqrt(v² + 2 g H) unless sound_speed is set), no acceleration.
// The bounds only refuse a dt the engine surely cannot reach.
void check_particle_time(const Checker& top, const SceneConfig& s) {
    if (!s.particles || s.particles->substeps > 0) return;
    const ParticleConfig& p = *s.particles;
    double need = 0;
    std::string rule, hint;
    if (p.solver == ParticleSolver::Muller) {
        double k_max = 0.0;
        for (const FluidType& f : p.fluids) k_max = std::max(k_max, double(f.stiffness));
        need = double(s.time.dt) * std::sqrt(k_max) / (double(p.cfl) * double(p.h));
        rule = "dt sqrt(k) / (cfl h) with k " + format_number(k_max) + ", h " + format_number(p.h);
        hint = "lower dt or the stiffness, or raise h or cfl";
    } else {
        const glm::dvec2 g(p.gravity);
        const double gl = glm::length(g);
        const glm::dvec2 down = gl > 0 ? g / gl : glm::dvec2(0.0);
        double speed = 0, depth = 0;
        for (const Block& b : p.blocks) {
            speed = std::max(speed, glm::length(glm::dvec2(b.velocity)));
            const glm::dvec2 lo(b.min), hi(b.max);
            depth = std::max(depth, std::abs(hi.x - lo.x) * std::abs(down.x) + std::abs(hi.y - lo.y) * std::abs(down.y));
        }
        for (const Hose& h : p.hoses) speed = std::max(speed, double(h.speed));
        for (const Burst& b : p.bursts) speed = std::max(speed, double(b.speed) + glm::length(glm::dvec2(b.velocity)));
        const double c0 = p.solver == ParticleSolver::Wcsph ? sph::wcsph_sound_speed(p, speed, depth) : 0.0;
        const double sub = sph::solver_dt(p, speed, 0.0, depth, c0);
        need = double(s.time.dt) / sub;
        rule = std::string(particle_solver_name(p.solver)) + "'s step rule allows " + format_number(sub) +
               " s at rest" + (p.solver == ParticleSolver::Wcsph ? ", with c0 " + format_number(c0) + " m/s" : "") +
               ", h " + format_number(p.h);
        hint = p.solver == ParticleSolver::Wcsph ? "lower dt or sound_speed, or raise h"
                                                 : "lower dt or the viscosity, or raise h or courant";
    }
    if (need > kMaxSubsteps) {
        const Checker time = top.child("time");
        time.fail("dt",
                  time.show("dt", s.time.dt) + " needs at least " + format_number(std::ceil(need)) +
                      " particle substeps per step (" + rule + ")",
                  "at most " + std::to_string(kMaxSubsteps) + " substeps (kMaxSubsteps): " + hint);
    }
}

template void scene_schema<Reader, SceneConfig>(Reader&, SceneConfig&);
template void scene_schema<Checker, const SceneConfig>(Checker&, const SceneConfig&);

template void scene_schema<Writer, const SceneConfig>(Writer&, const SceneConfig&);
}  // namespace slosh::scene
