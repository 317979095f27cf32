#include "sph/kernels.hpp"

#include <cmath>
#include <numbers>

namespace slosh::sph {

namespace {
constexpr double kPi = std::numbers::pi;
}

KernelConstants::KernelConstants(double h_)
    : h(h_),
      poly6(4.0 / (kPi * std::pow(h_, 8))),
      grad_poly6(-24.0 / (kPi * std::pow(h_, 8))),
      lap_poly6(-48.0 / (kPi * std::pow(h_, 8))),
      grad_spiky(-30.0 / (kPi * std::pow(h_, 5))),
      lap_visc(40.0 / (kPi * std::pow(h_, 5))) {}

double KernelConstants::W_poly6(double r2) const {
    const double d = h * h - r2;
    return d > 0 ? poly6 * d * d * d : 0.0;
}

double lattice_mass(double rest_density, double spacing, double h) {
    const KernelConstants k(h);
    // Lattice points within h of the origin: |i|, |j| <= reach. The scene's bounds keep
    // h / spacing small (docs/scenes.md); the sum is in double, indices never overflow.
    const long reach = long(std::ceil(h / spacing));
    double sum = 0;
    for (long j = -reach; j <= reach; ++j)
        for (long i = -reach; i <= reach; ++i) sum += k.W_poly6(spacing * spacing * (double(i) * double(i) + double(j) * double(j)));
    return rest_density / sum;
}

SmoothingKernel::SmoothingKernel(ParticleKernel t, double h_) : type(t), h(h_) {
    sigma = t == ParticleKernel::Cubic ? 40.0 / (7.0 * kPi * h * h) : 7.0 / (kPi * h * h);
}

double SmoothingKernel::W(double r) const {
    const double q = r / h;
    if (q >= 1.0) return 0.0;
    if (type == ParticleKernel::Wendland) {
        const double a = 1.0 - q;
        return sigma * a * a * a * a * (1.0 + 4.0 * q);
    }
    if (q <= 0.5) return sigma * (6.0 * q * q * (q - 1.0) + 1.0);
    const double a = 1.0 - q;
    return sigma * 2.0 * a * a * a;
}

double SmoothingKernel::dW(double r) const {
    const double q = r / h;
    if (q >= 1.0) return 0.0;
    if (type == ParticleKernel::Wendland) {
        const double a = 1.0 - q;
        return -(sigma / h) * 20.0 * q * a * a * a;
    }
    if (q <= 0.5) return (sigma / h) * 6.0 * q * (3.0 * q - 2.0);
    const double a = 1.0 - q;
    return -(sigma / h) * 6.0 * a * a;
}

double lattice_volume(ParticleKernel type, double spacing, double h) {
    const SmoothingKernel k(type, h);
    const long reach = long(std::ceil(h / spacing));
    double sum = 0;
    for (long j = -reach; j <= reach; ++j)
        for (long i = -reach; i <= reach; ++i) sum += k.W(spacing * std::sqrt(double(i) * double(i) + double(j) * double(j)));
    return 1.0 / sum;
}

double lattice_mass(const ParticleConfig& cfg, int fluid) {
    const double rho0 = double(cfg.fluids[std::size_t(fluid)].rest_density);
    if (cfg.solver == ParticleSolver::Muller) return lattice_mass(rho0, double(cfg.lattice()), double(cfg.h));
    return rho0 * lattice_volume(cfg.kernel, double(cfg.lattice()), double(cfg.h));
}

double pbf_lattice_denominator(const ParticleConfig& cfg) {
    const double s = cfg.lattice(), h = cfg.h;
    const SmoothingKernel k(cfg.kernel, h);
    const double V0 = lattice_volume(cfg.kernel, s, h);
    const double m = cfg.fluids.empty() ? V0 * 1000.0 : double(cfg.fluids[0].rest_density) * V0;
    const long reach = long(std::ceil(h / s)) + 1;
    double sum = 0;
    for (long j = -reach; j <= reach; ++j)
        for (long i = -reach; i <= reach; ++i) {
            if (i == 0 && j == 0) continue;
            const double g = k.dW(s * std::sqrt(double(i * i + j * j)));
            sum += V0 * V0 * g * g / m;
        }
    return sum;
}

}  // namespace slosh::sph
