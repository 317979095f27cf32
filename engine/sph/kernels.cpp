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

}  // namespace slosh::sph
