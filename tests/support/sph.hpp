#pragma once
// Helpers the particle-fluid tests share: fluid types and the three-fluid configuration,
// conversions to the double reference, a one-fluid scene around a ParticleConfig, and the
// live particles of a Simulation in double with the sums the physics tests take over them.
#include <random>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "reference/sph_reference.hpp"
#include "slosh/scene.hpp"
#include "slosh/simulation.hpp"
#include "sph/boundary.hpp"
#include "sph/emission.hpp"
#include "sph/particle_fluid.hpp"

namespace slosh::test {

// A fluid type; the numbers are rounded to float as the scene holds them.
FluidType fluid(std::string name, double rho0, double k, double mu, double sigma = 0.0, double colour = 0.0);

// Water, oil and brine: three rest densities, stiffnesses, viscosities, surface tensions and
// interface colours, with interface tension 2 and h = 0.05 m in `domain`. Callers add the
// obstacles, kill zones and capacity they need.
ParticleConfig three_fluids(glm::vec2 domain);

// Particles in double for the reference: downloaded from the GPU (with the densities,
// pressures and accelerations the GPU computed) ...
reference::sph::Particles to_reference(const sph::ParticleData& d);
// ... or the same float inputs a float solver starts from (positions, velocities and
// masses rounded to float first).
reference::sph::Particles to_reference(const std::vector<sph::NewParticle>& ps);
// The engine's boundary particles (sph/boundary.cpp, input preparation shared by every
// solver) in double for the incompressible solvers' reference.
reference::sph::Boundary to_reference(const sph::BoundaryParticles& b);

// Exact signed distance (> 0 outside) to an obstacle in double, written independently of the
// engine's float geometry::signed_distance.
double distance(const Obstacle& o, glm::dvec2 x);

// The incompressible solvers' kernel-test input: a lattice 4 % tighter than the rest spacing over
// [0.012, extent) with +-2 mm jitter, random velocities in +-0.5 m/s, fluid 1 with probability
// 0.3, masses the lattice mass +-10 %, cells within 1 cm of an obstacle left out.
std::vector<sph::NewParticle> jittered_two_fluid_lattice(const ParticleConfig& c, std::mt19937& rng, glm::dvec2 extent);

// A scene holding only `pc`: one step per frame of `dt`, a 32-pixel image.
SceneConfig scene_of(const ParticleConfig& pc, float dt = 1.0f / 60.0f);

// One live particle of a snapshot, in double.
struct P {
    glm::dvec2 x, v;
    double m;
    int fluid;
    double rho, p;
};

// The live particles of the simulation's snapshot, in slot order (blocking).
std::vector<P> particles(Simulation& sim);
double kinetic(const std::vector<P>& ps);     // sum of m |v|^2 / 2
double max_speed(const std::vector<P>& ps);
// Sum of the live masses in snapshot (slot) order: the same float values in the same order
// give the same double, bit for bit.
double total_mass(const std::vector<P>& ps);
bool finite(const P& p);   // position, velocity, density and pressure

}  // namespace slosh::test
