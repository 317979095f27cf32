// The scene API (docs/scenes.md): parse_scene and load_scene read a document's types with the
// Reader and check its values with the Checker, validate checks a config built in code with
// the same Checker, so both give the same messages. Errors are values at this edge: the
// schema throws a SceneError that never leaves this file's functions.
#include "slosh/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>

#include "geometry/lattice.hpp"
#include "sph/emission.hpp"
#include "scene/file.hpp"
#include "scene/text.hpp"
#include "scene/overrides.hpp"
#include "scene/schema.hpp"

namespace slosh {

using scene::Checker;
using scene::KeyPath;
using scene::Reader;
using scene::SceneError;

bool GridConfig::has_velocity() const {
    const auto non_zero = [](glm::vec2 v) { return v.x != 0.0f || v.y != 0.0f; };
    return !initial_u.empty() || !initial_v.empty() ||
           std::any_of(emitters.begin(), emitters.end(), [&](const Emitter& e) { return non_zero(e.force); }) ||
           std::any_of(splats.begin(), splats.end(), [&](const Splat& s) { return non_zero(s.velocity); });
}

int GridConfig::diffusion_sweeps(double diffusivity, double dt) const {
    const double a = diffusivity * dt / (double(h()) * double(h()));
    if (diffusion_tolerance <= 0.0f || !(a > 0.0)) return diffusion_iterations;
    // ||x_n - x*|| <= ||J||^n ||x0 - x*|| with ||J|| <= 4a / (1 + 4a) (each of the four
    // neighbour terms, ghost or fluid, weighs a / (1 + 4a)) and ||x0 - x*|| = a ||L x*|| <= 8a ||x0||.
    const double rho = 4.0 * a / (1.0 + 4.0 * a);
    double bound = 8.0 * a * rho;
    int n = 1;
    while (n < diffusion_iterations && bound > double(diffusion_tolerance)) {
        bound *= rho;
        ++n;
    }
    return n;
}

int GridConfig::dye_diffusion_sweeps(double dt) const {
    int n = 0;
    for (const DyeLayer& l : layers)
        if (l.diffusion > 0) n = std::max(n, diffusion_sweeps(double(l.diffusion), dt));
    return n > 0 ? n : diffusion_iterations;
}

void apply_grid_preset(GridConfig& g, GridPreset preset) {
    GridConfig knobs;   // GridPreset::Default: the struct's own defaults
    if (preset == GridPreset::Stam2003) {
        knobs.solver = Solver::Jacobi;
        knobs.pressure_iterations = 40;
        knobs.pressure_warm_start = false;
        knobs.diffusion_iterations = 20;
        knobs.diffusion_tolerance = 0.0f;   // Stam's fixed 20 sweeps
        knobs.advection = Advection::SemiLagrangian;
        knobs.interpolation = Interpolation::Linear;
        knobs.backtrace = Backtrace::Euler;
        knobs.pressure_tolerance = 0.0f;
        knobs.velocity_step = VelocityStep::Stam;
    }
    g.solver = knobs.solver;
    g.pressure_iterations = knobs.pressure_iterations;
    g.pressure_warm_start = knobs.pressure_warm_start;
    g.diffusion_iterations = knobs.diffusion_iterations;
    g.diffusion_tolerance = knobs.diffusion_tolerance;
    g.advection = knobs.advection;
    g.interpolation = knobs.interpolation;
    g.velocity_advection = knobs.velocity_advection;   // unset: the velocity follows `advection`
    g.backtrace = knobs.backtrace;
    g.pressure_tolerance = knobs.pressure_tolerance;
    g.velocity_step = knobs.velocity_step;
}

glm::vec2 particle_domain(const SceneConfig& scene) {
    // With a grid both systems share its domain (a given domain must equal it, validate).
    if (scene.grid) return scene.grid->extent();
    return scene.particles ? scene.particles->domain : glm::vec2(0.0f);
}

glm::dvec2 neighbour_grid(glm::vec2 domain, float h) {
    // As the engine sizes it: float division, then ceil, at least one cell a side.
    return {std::max(1.0, double(std::ceil(domain.x / h))), std::max(1.0, double(std::ceil(domain.y / h)))};
}

std::int64_t block_particle_count(const ParticleConfig& p) {
    constexpr std::int64_t kSaturated = std::int64_t(1) << 62;
    std::int64_t total = 0;
    for (const Block& b : p.blocks) {
        const glm::dvec2 size(double(b.max.x) - double(b.min.x), double(b.max.y) - double(b.min.y));
        total = std::min(kSaturated, total + geometry::lattice_points(size, double(p.lattice())));
    }
    // The points in obstacles are not placed (sph::block_particles): counted one by one where
    // the lattice is small enough to place at all; a larger one is over any capacity anyway.
    if (p.obstacles.empty() || total > std::int64_t(kMaxParticles) * 4) return total;
    return std::int64_t(sph::block_particles(p).size());
}

std::string scene_label(const SceneConfig& scene) {
    return scene::show_source(scene.source.empty() ? scene.name : scene.source);
}

std::string echo_input(std::string_view text) { return scene::clip(scene::escape(text)); }

Result<bool> validate(const SceneConfig& s) {
    try {
        Checker c(nullptr);
        scene::scene_schema(c, s);
        return true;
    } catch (const SceneError& e) {
        return Result<bool>::failure(ErrorKind::BadScene, scene::format_error(scene_label(s), e));
    } catch (const std::exception& e) {   // std::bad_alloc: still an error value
        return Result<bool>::failure(ErrorKind::BadScene,
                                     scene::format_message(scene_label(s), e.what(), "a scene this machine can check"));
    }
}

namespace {

// What a valid scene's reader leaves to fill in: the particle domain, unit hose directions.
void finish(SceneConfig& s) {
    if (!s.particles) return;
    s.particles->domain = particle_domain(s);
    for (Hose& h : s.particles->hoses) {
        // Left as it is when already of unit length (to float precision), so reading a
        // scene written by to_json gives back the same numbers.
        const double length = std::hypot(double(h.direction.x), double(h.direction.y));
        if (std::abs(length - 1.0) > 1e-7)
            h.direction = glm::vec2(float(double(h.direction.x) / length), float(double(h.direction.y) / length));
    }
}

// The source a message names: the override an error lies in (or contains), else the file.
std::string error_source(std::string_view source, const KeyPath& path, const std::vector<scene::Override>& applied) {
    for (auto it = applied.rbegin(); it != applied.rend(); ++it) {
        if (path.within(it->path) || it->path.within(path)) return scene::override_label(it->text);
    }
    std::string label = scene::show_source(source);
    if (!applied.empty())
        label += " (with " + std::to_string(applied.size()) + " --set override" + (applied.size() > 1 ? "s" : "") + ")";
    return label;
}

}  // namespace

Result<SceneConfig> parse_scene(std::string_view text, std::string_view source, const std::vector<std::string>& overrides) {
    using R = Result<SceneConfig>;
    try {
        scene::Document doc = scene::parse_document(text, source);
        if (!doc.error.empty()) return R::failure(ErrorKind::BadScene, doc.error);
        if (overrides.size() > std::size_t(kMaxOverrides))
            return R::failure(ErrorKind::BadScene,
                              scene::format_message(source, std::to_string(overrides.size()) + " --set overrides",
                                                    "at most " + std::to_string(kMaxOverrides) + " (kMaxOverrides)"));
        std::vector<scene::Override> applied;
        for (const std::string& text_of : overrides) {
            try {
                scene::Override o = scene::parse_override(text_of);
                scene::apply_override(doc.value, o);
                applied.push_back(std::move(o));
            } catch (const SceneError& e) {
                return R::failure(ErrorKind::BadScene,
                                  scene::format_message(scene::override_label(text_of), e.what, e.allowed));
            }
        }
        SceneConfig s;
        try {
            Reader reader(&doc.value);
            scene::scene_schema(reader, s);
            Checker checker(&doc.value);
            scene::scene_schema(checker, std::as_const(s));
        } catch (const SceneError& e) {
            return R::failure(ErrorKind::BadScene, scene::format_error(error_source(source, e.path, applied), e));
        }
        finish(s);
        s.source = std::string(source);
        return s;
    } catch (const std::exception& e) {  // std::bad_alloc: still an error value
        return R::failure(ErrorKind::BadScene,
                          scene::format_message(source, e.what(), "a scene this machine can load"));
    }
}

std::string to_json(const SceneConfig& s) {
    scene::json out = scene::json::object();
    scene::Writer writer(out);
    scene::scene_schema(writer, s);
    // A config that does not validate may hold text that is not UTF-8: written replaced, never thrown.
    return out.dump(2, ' ', false, scene::json::error_handler_t::replace) + "\n";
}

Result<SceneConfig> apply_overrides(const SceneConfig& s, const std::vector<std::string>& overrides) {
    const std::string source = s.source.empty() ? s.name : s.source;
    return parse_scene(to_json(s), source, overrides);
}

Result<SceneConfig> load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    Result<std::string> text = scene::read_file(path, "a readable JSON scene file");
    if (!text) return Result<SceneConfig>(text.failure_info());
    return parse_scene(*text, path.string(), overrides);
}

}  // namespace slosh
