#pragma once
// CPU twin of the SPH kernels (docs/kernels.md, "Particle fluid"), written from Müller et al.
// 2003 / 2005 and that page, independently of the GLSL, in double precision with brute-force
// O(n^2) neighbour search.
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/scene.hpp"

namespace slosh::reference::sph {

// 2D kernels with support h (docs/kernels.md "Kernels"); zero for r > h.
struct Kernels {
    double h;
    double poly6(double r) const;
    glm::dvec2 grad_poly6(glm::dvec2 d) const;   // d = x_i - x_j
    double lap_poly6(double r) const;
    double spiky(double r) const;
    glm::dvec2 grad_spiky(glm::dvec2 d) const;   // 0 at d = 0
    double lap_visc(double r) const;
};

// Structure of arrays, one entry per particle slot; m == 0 marks a dead slot.
struct Particles {
    std::vector<glm::dvec2> x, v, a;
    std::vector<double> m, rho, p;
    std::vector<int> fluid;
    std::size_t size() const { return x.size(); }
    void push(glm::dvec2 pos, glm::dvec2 vel, double mass, int f);
};

// For each live particle i, the live j != i with |x_i - x_j| <= h, ascending.
std::vector<std::vector<int>> neighbours(const Particles& p, double h);

// Density and pressure (equation of state from cfg.eos).
void density(const ParticleConfig& cfg, Particles& p);
// Acceleration from pressure, viscosity, surface and interface tension, and gravity.
void forces(const ParticleConfig& cfg, Particles& p);
// Semi-implicit Euler, then obstacles, walls, kill zones.
void integrate(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt);
// The same with moving obstacles: obstacle k moves at obstacle_velocity[k] (missing: still);
// the contact response works on the velocity relative to the obstacle.
void integrate(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt,
               const std::vector<glm::dvec2>& obstacle_velocity);

// Signed distance to an obstacle (> 0 outside) and its unit gradient.
double obstacle_distance(const Obstacle& o, glm::dvec2 x, glm::dvec2* gradient);

// density -> forces -> integrate.
void step(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt);

// Mass of a lattice particle (docs/kernels.md "Particle mass from a lattice"):
// rho0 / sum_j W_poly6(|x_0 - x_j|) over the infinite square lattice of spacing s (j includes 0).
// (Same argument order as the engine's sph::lattice_mass.)
double lattice_mass(double rho0, double s, double h);

// Upper bound on an adaptive substep (docs/kernels.md "Time step") from the current state:
// min(cfl h / (c_max + |v|_max), 0.125 h^2 min(rho_self) / max(mu), 0.25 sqrt(h / |a|_max)),
// c = sqrt(k), rho_self = m W(0) at the lattice mass m, over cfg.fluids and the live
// particles; a term whose denominator is 0 is dropped (infinity when all are).
double adaptive_dt(const ParticleConfig& cfg, const Particles& p);

// Boundary skin b = 0.1 h.
inline double skin(const ParticleConfig& cfg) { return 0.1 * double(cfg.h); }

// Diagnostics.
double kinetic_energy(const Particles& p);
double potential_energy(const Particles& p, glm::dvec2 gravity);   // -sum m g.x
glm::dvec2 momentum(const Particles& p);

}  // namespace slosh::reference::sph
