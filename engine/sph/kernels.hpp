#pragma once
// The SPH smoothing kernels' constants, computed once on the host in double and handed to the
// GLSL (SphSystem) and the bench's CPU baseline (docs/kernels.md "Kernels": 2D normalisations).
namespace slosh::sph {

struct KernelConstants {
    double h, poly6, grad_poly6, lap_poly6, grad_spiky, lap_visc;
    explicit KernelConstants(double h);
    double W_poly6(double r2) const;   // of r² (0 for r ≥ h)
};

// The mass that makes a full square lattice of `spacing` exactly `rest_density`:
// ρ0 / Σ_j W_poly6(|x_0 − x_j|) over the infinite lattice (j includes 0).
double lattice_mass(double rest_density, double spacing, double h);

}  // namespace slosh::sph
