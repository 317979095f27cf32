#pragma once
// The SPH smoothing kernels' constants, computed once on the host in double and handed to the
// GLSL (SphSystem) and the bench's CPU baseline (docs/kernels.md "Kernels": 2D normalisations).
#include "slosh/scene.hpp"

namespace slosh::sph {

// Müller's kernels (the muller solver).
struct KernelConstants {
    double h, poly6, grad_poly6, lap_poly6, grad_spiky, lap_visc;
    explicit KernelConstants(double h);
    double W_poly6(double r2) const;   // of r² (0 for r ≥ h)
};

// The mass that makes a full square lattice of `spacing` exactly `rest_density`:
// ρ0 / Σ_j W_poly6(|x_0 − x_j|) over the infinite lattice (j includes 0).
double lattice_mass(double rest_density, double spacing, double h);

// The incompressible solvers' kernel (cubic spline or Wendland C2, support h, 2D).
struct SmoothingKernel {
    ParticleKernel type = ParticleKernel::Cubic;
    double h = 0, sigma = 0;   // W = sigma f(r / h); dW/dr = (sigma / h) f'(r / h)
    SmoothingKernel(ParticleKernel type, double h);
    double W(double r) const;
    double dW(double r) const;   // dW/dr, <= 0
};

// The rest volume of a lattice particle, 1 / Σ_j W(|x_0 − x_j|) over the infinite square
// lattice of `spacing` (j includes 0): a full lattice has theta = 1 exactly.
double lattice_volume(ParticleKernel type, double spacing, double h);

// The mass of a lattice particle of fluid `fluid` for the configuration's solver: rho0 times
// the lattice volume of its kernel (muller: the poly6 lattice mass above).
double lattice_mass(const ParticleConfig& cfg, int fluid);

// PBF's lattice denominator: Σ_{j != 0} w V0² |W'(r_j)|² over the lattice (w = 1 / m of fluid
// 0), the scale of the constraint relaxation eps.
double pbf_lattice_denominator(const ParticleConfig& cfg);
// PBF's tensile term s_corr = -k (W(r) / W(dq))^4 (Macklin & Müller 2013 eq. 13): dq / h.
inline constexpr double kPbfTensileDq = 0.2;

}  // namespace slosh::sph
