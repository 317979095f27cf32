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

// 2D poly6 normalisation 4/(pi h^8) and friends, in double: the one place the host computes
// kernel constants (docs/kernels.md "Kernels").
struct KernelConstants {
    double h, poly6, grad_poly6, lap_poly6, grad_spiky, lap_visc;
    explicit KernelConstants(double h);
    double W_poly6(double r2) const;
};

// Mass that gives a full square lattice of `spacing` exactly `rest_density`.
double lattice_mass(double rest_density, double spacing, double h);

// The particles of every block (row by row, blocks in scene order).
std::vector<NewParticle> block_particles(const ParticleConfig& cfg);

// Emission during the step [t, t + dt): hoses and bursts due. Holds each hose's fractional
// particle count between steps.
class Emitters {
public:
    explicit Emitters(const ParticleConfig& cfg);
    std::vector<NewParticle> emit(double t, double dt);

private:
    const ParticleConfig& cfg_;
    std::vector<double> hose_front_;   // distance of each hose's newest row from its nozzle
    std::vector<bool> burst_done_;
    std::vector<double> fluid_mass_;
};

// The substep size the adaptive rule allows (docs/kernels.md "Time step").
double adaptive_dt(const ParticleConfig& cfg, double max_speed, double max_accel);

}  // namespace slosh::sph
