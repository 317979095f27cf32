#include "sph/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sph/kernels.hpp"

namespace slosh::sph {

namespace {

constexpr double kPi = std::numbers::pi;

void add(BoundaryParticles& b, double x, double y, double V, glm::vec2 v = {0.0f, 0.0f}) {
    b.x.push_back({float(x), float(y)});
    b.V.push_back(float(V));
    b.v.push_back(v);
}

// A box: the lattice cells of its original size (nx x ny, at least one each) `layers` deep
// from its faces (all of them when it is thinner), stretched over its current extent.
void box_particles(const Obstacle& original, const Obstacle& now, double s, int layers, double V0, glm::vec2 vel,
                   BoundaryParticles& b) {
    const int nx = std::max(1, int(std::lround((double(original.max.x) - original.min.x) / s)));
    const int ny = std::max(1, int(std::lround((double(original.max.y) - original.min.y) / s)));
    const double sx = (double(now.max.x) - now.min.x) / nx, sy = (double(now.max.y) - now.min.y) / ny;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            if (i >= layers && i < nx - layers && j >= layers && j < ny - layers) continue;
            add(b, now.min.x + (i + 0.5) * sx, now.min.y + (j + 0.5) * sy, V0 * sx * sy / (s * s), vel);
        }
}

// A circle: `layers` rings at R - (k + 1/2) s with arc spacing ~s (their counts from the
// original radius), or one particle at the centre standing for what is left of the disc.
void circle_particles(const Obstacle& original, const Obstacle& now, double s, int layers, double V0, glm::vec2 vel,
                      BoundaryParticles& b) {
    const double R0 = original.radius, scale = double(now.radius) / std::max(double(original.radius), 1e-30);
    for (int k = 0; k < layers; ++k) {
        const double r0 = R0 - (k + 0.5) * s;
        if (r0 <= 0.25 * s) {
            const double rest = std::max(R0 - k * s, 0.0);
            add(b, now.center.x, now.center.y, V0 * kPi * rest * rest * scale * scale / (s * s), vel);
            break;
        }
        const int n = std::max(3, int(std::lround(2 * kPi * r0 / s)));
        const double r = r0 * scale;
        for (int q = 0; q < n; ++q) {
            const double a = 2 * kPi * (q + 0.5 * k) / n;
            add(b, now.center.x + r * std::cos(a), now.center.y + r * std::sin(a), V0 * (2 * kPi * r / n) / s, vel);
        }
    }
}

void obstacle_particles(const ParticleConfig& cfg, const Obstacle& original, const Obstacle& now, glm::vec2 vel,
                        BoundaryParticles& b) {
    const double s = cfg.lattice(), V0 = lattice_volume(cfg.kernel, s, cfg.h);
    if (original.shape == Obstacle::Shape::Box) box_particles(original, now, s, boundary_layers(cfg), V0, vel, b);
    else circle_particles(original, now, s, boundary_layers(cfg), V0, vel, b);
}

}  // namespace

int boundary_layers(const ParticleConfig& cfg) {
    return std::max(1, int(std::ceil(double(cfg.h) / double(cfg.lattice()) - 1e-6)));
}

BoundaryParticles boundary_particles(const ParticleConfig& cfg, glm::vec2 domain) {
    BoundaryParticles b;
    const double s = cfg.lattice(), V0 = lattice_volume(cfg.kernel, s, cfg.h);
    const int L = boundary_layers(cfg);
    const double W = domain.x, H = domain.y;
    // Along each wall, round(length / s) particles per layer, stretched to fit it exactly
    // (exactly the lattice when the length is a multiple of s); the corners on the lattice.
    const int nx = std::max(1, int(std::lround(W / s))), ny = std::max(1, int(std::lround(H / s)));
    const double sx = W / nx, sy = H / ny;
    for (int k = 0; k < L; ++k) {
        const double o = (k + 0.5) * s;
        for (int i = 0; i < nx; ++i) {
            add(b, (i + 0.5) * sx, -o, V0 * sx / s);
            add(b, (i + 0.5) * sx, H + o, V0 * sx / s);
        }
        for (int j = 0; j < ny; ++j) {
            add(b, -o, (j + 0.5) * sy, V0 * sy / s);
            add(b, W + o, (j + 0.5) * sy, V0 * sy / s);
        }
        for (int q = 0; q < L; ++q) {
            const double p = (q + 0.5) * s;
            add(b, -o, -p, V0);
            add(b, W + o, -p, V0);
            add(b, -o, H + p, V0);
            add(b, W + o, H + p, V0);
        }
    }
    for (const Obstacle& o : cfg.obstacles) {
        b.begin.push_back(std::uint32_t(b.size()));
        obstacle_particles(cfg, o, o, {0.0f, 0.0f}, b);
    }
    b.begin.push_back(std::uint32_t(b.size()));
    return b;
}

void place_obstacle(const ParticleConfig& cfg, std::size_t k, const Obstacle& where, glm::vec2 velocity,
                    BoundaryParticles& b) {
    BoundaryParticles one;
    obstacle_particles(cfg, cfg.obstacles[k], where, velocity, one);
    const std::uint32_t first = b.begin[k];
    for (std::size_t q = 0; q < one.size() && first + q < b.begin[k + 1]; ++q) {
        b.x[first + q] = one.x[q];
        b.v[first + q] = one.v[q];
        b.V[first + q] = one.V[q];
    }
}

}  // namespace slosh::sph
