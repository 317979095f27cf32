// Advice on valid but risky settings (scene_warnings): each a sentence naming the source and
// the key, printed by `slosh run` and `slosh validate`.
#include <cmath>
#include <cstdio>

#include "geometry/lattice.hpp"
#include "scene/text.hpp"
#include "slosh/scene.hpp"

namespace slosh {

std::vector<std::string> scene_warnings(const SceneConfig& scene) {
    std::vector<std::string> out;
    if (!scene.particles) return out;
    const std::string label = scene_label(scene);
    const ParticleConfig& p = *scene.particles;
    for (std::size_t k = 0; k < p.fluids.size() && p.solver == ParticleSolver::Muller; ++k) {
        const FluidType& f = p.fluids[k];
        const double minimum = 0.005 * double(f.rest_density) * double(p.h) * std::sqrt(double(f.stiffness));
        if (double(f.viscosity) >= minimum) continue;
        char text[400];
        std::snprintf(text, sizeof(text),
                      "particles.fluids[%zu].viscosity: %g is below %.3g = 0.005 rest_density h sqrt(stiffness); "
                      "the pressure noise is not damped and the fluid may boil at rest (docs/stability.md)",
                      k, double(f.viscosity), minimum);
        out.push_back(label + ": " + text);
    }
    // Rows leave a hose gap = speed n / rate apart (n slots across the nozzle); closer than
    // the lattice spacing s, the stream starts compressed and sprays (docs/stability.md).
    // Outside Müller's mode the engine emits at the rate that fits (sph::hose_rate).
    const double s = double(p.lattice());
    for (const HoseClamp& c : hose_clamps(p)) {
        const Hose& h = p.hoses[c.hose];
        const double n = double(geometry::nozzle_slots(double(h.width), s));
        const double gap = double(h.speed) * n / double(h.rate);
        const bool wcsph = p.solver == ParticleSolver::Wcsph;
        char text[600];
        std::snprintf(text, sizeof(text),
                      "particles.hoses[%zu].rate: %g particles/s puts its rows %.3g m apart, closer than %sthe lattice "
                      "spacing %.3g m, so the stream starts compressed; at most %.4g particles/s fit "
                      "(speed x %g across / spacing%s)%s",
                      c.hose, double(h.rate), gap, wcsph ? "1.25 x " : "", s, double(c.allowed), n,
                      wcsph ? " x 0.8 for wcsph" : "", c.clamped ? "; the engine emits at that rate" : "");
        out.push_back(label + ": " + text);
    }
    return out;
}

}  // namespace slosh
