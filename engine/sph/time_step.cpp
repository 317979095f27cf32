#include "sph/time_step.hpp"

#include <algorithm>
#include <cmath>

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
