// Advice on valid but risky settings (scene_warnings): each a sentence naming the source and
// the key, printed by `slosh run` and `slosh validate`.
#include <cmath>
#include <cstdio>

#include "geometry/lattice.hpp"
#include "scene/text.hpp"
#include "slosh/scene.hpp"

namespace slosh {

namespace {

// A hose's rows may sit this much closer than the lattice spacing before it is reported
// (float noise in rate, speed and width; a stream 1 % denser than rest is harmless).
constexpr double kHoseGapTolerance = 0.01;

}  // namespace

std::vector<std::string> scene_warnings(const SceneConfig& scene) {
    std::vector<std::string> out;
    if (!scene.particles) return out;
    const std::string label = scene_label(scene);
    const ParticleConfig& p = *scene.particles;
    for (std::size_t k = 0; k < p.fluids.size(); ++k) {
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
    const double s = double(p.lattice());
    for (std::size_t k = 0; k < p.hoses.size(); ++k) {
        const Hose& h = p.hoses[k];
        const double n = double(geometry::nozzle_slots(double(h.width), s));
        const double gap = double(h.speed) * n / double(h.rate);
        if (!(gap < s * (1.0 - kHoseGapTolerance))) continue;
        char text[400];
        std::snprintf(text, sizeof(text),
                      "particles.hoses[%zu].rate: %g particles/s puts its rows %.3g m apart, closer than the lattice "
                      "spacing %.3g m, so the stream starts compressed; at most %.4g particles/s fit "
                      "(speed x %g across / spacing)",
                      k, double(h.rate), gap, s, double(h.speed) * n / s, n);
        out.push_back(label + ": " + text);
    }
    return out;
}

}  // namespace slosh
