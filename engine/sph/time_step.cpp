#include "sph/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sph/kernels.hpp"

namespace slosh::sph {

double adaptive_dt(const ParticleConfig& cfg, double max_speed, double max_accel) {
    const double h = cfg.h;
    // The viscous condition dt <= 0.125 h^2 rho / mu holds for the smallest density a
    // particle can have, not the rest density: a lone particle or a thin splash sums only its
    // own mass, rho >= m W(0) = m 4/(pi h^2) (about rho0/pi at the lattice mass).
    double c = 0, rho_min = 1e300, mu_max = 0;
    for (const FluidType& f : cfg.fluids) {
        c = std::max(c, std::sqrt(double(f.stiffness)));
        const double self = lattice_mass(double(f.rest_density), cfg.lattice(), h) * KernelConstants(h).poly6 * std::pow(h, 6);
        rho_min = std::min(rho_min, self);
        mu_max = std::max(mu_max, double(f.viscosity));
    }
    double dt = double(cfg.cfl) * h / (c + max_speed);
    if (mu_max > 0) dt = std::min(dt, 0.125 * h * h * rho_min / mu_max);
    if (max_accel > 0) dt = std::min(dt, 0.25 * std::sqrt(h / max_accel));
    return dt;
}

}  // namespace slosh::sph

namespace slosh::sph {

double solver_dt(const ParticleConfig& cfg, double max_speed, double max_accel, double depth, double c0) {
    const double h = cfg.h, s = cfg.lattice(), g = std::sqrt(double(cfg.gravity.x) * cfg.gravity.x + double(cfg.gravity.y) * cfg.gravity.y);
    double dt;
    if (cfg.solver == ParticleSolver::Wcsph) {
        dt = 0.2 * h / (c0 + max_speed);
        if (max_accel > 0) dt = std::min(dt, 0.25 * std::sqrt(h / max_accel));
    } else {
        const double speed = std::max(max_speed, std::sqrt(g * std::max(depth, 0.0)));
        dt = speed > 0 ? double(cfg.courant_number()) * s / speed : 1e30;
    }
    const double self = lattice_volume(cfg.kernel, s, h) * SmoothingKernel(cfg.kernel, h).W(0.0);
    for (const FluidType& f : cfg.fluids) {
        if (f.viscosity > 0) dt = std::min(dt, 0.125 * h * h * double(f.rest_density) * self / double(f.viscosity));
        // Capillary waves of the lattice's wavelength (Brackbill et al. 1992, eq. 61, with the
        // spacing as the grid size), dt < sqrt(rho s^3 / (2 pi sigma)), times 0.2: the
        // cohesion's pair springs (Akinci et al. 2013) ring faster than the shortest wave
        // (their frequency sqrt(|a_coh| / h) ~ 5x; docs/stability.md).
        if (f.surface_tension > 0)
            dt = std::min(dt, 0.2 * std::sqrt(double(f.rest_density) * s * s * s / (2.0 * std::numbers::pi * double(f.surface_tension))));
    }
    return dt;
}

double wcsph_sound_speed(const ParticleConfig& cfg, double v_src, double fill_height) {
    if (cfg.sound_speed > 0) return cfg.sound_speed;
    const double g = std::sqrt(double(cfg.gravity.x) * cfg.gravity.x + double(cfg.gravity.y) * cfg.gravity.y);
    const double v = std::sqrt(v_src * v_src + 2.0 * g * std::max(fill_height, 0.0));
    return std::max(10.0 * v, 1e-3);
}

}  // namespace slosh::sph
