#pragma once
// Where particles come from (host side, deterministic): blocks filled at t = 0, hoses,
// bursts. Shared by the GPU solver and the tests' reference runs.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/scene.hpp"

namespace slosh::sph {

struct NewParticle {
    glm::dvec2 x, v;
    double m;
    int fluid;
};

// Whether a lattice point at x stands in an obstacle: its centre closer than s/2 to it (its
// lattice cell overlaps the solid), where the incompressible solvers' boundary particles stand.
bool in_solid(const ParticleConfig& cfg, glm::dvec2 x);

// The particles of every block (row by row, blocks in scene order), less those in an obstacle
// (in_solid): a block may overlap the level's solids and fills only around them.
std::vector<NewParticle> block_particles(const ParticleConfig& cfg);

// The rate a hose emits at: its own, clamped to the most its lattice holds (slosh::hose_clamps
// lists the clamped ones); 0 for a hose that cannot emit (no speed or no rate).
double hose_rate(const ParticleConfig& cfg, const Hose& hose);
// The most a hose's lattice holds, or its own rate when that is less (any solver).
double hose_lattice_rate(const ParticleConfig& cfg, const Hose& hose);
// Rows may sit this much closer than the lattice spacing before a hose counts as over its rate.
inline constexpr double kHoseGapTolerance = 0.01;

// Emission during the step [t, t + dt): hoses and bursts due. Holds each hose's fractional
// particle count between steps.
class Emitters {
public:
    explicit Emitters(const ParticleConfig& cfg);
    std::vector<NewParticle> emit(double t, double dt);

private:
    const ParticleConfig& cfg_;
    std::vector<double> hose_front_;   // distance of each hose's newest row from its nozzle
    std::vector<double> rate_;         // each hose's rate after the clamp
    std::vector<bool> burst_done_;
    std::vector<double> fluid_mass_;
};

}  // namespace slosh::sph
