#include "sph/emission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "geometry/distance.hpp"
#include "geometry/lattice.hpp"
#include "sph/kernels.hpp"

namespace slosh::sph {

namespace {
constexpr double kPi = std::numbers::pi;
}

bool in_solid(const ParticleConfig& cfg, glm::dvec2 x) {
    // Just under s/2: a point on a lattice aligned with the solid's face (s/2 away) stays.
    const float half = 0.499f * cfg.lattice();
    for (const Obstacle& o : cfg.obstacles)
        if (geometry::signed_distance(o, glm::vec2(x)) < half) return true;
    return false;
}

std::vector<NewParticle> block_particles(const ParticleConfig& cfg) {
    std::vector<NewParticle> out;
    const double s = cfg.lattice();
    for (const Block& b : cfg.blocks) {
        const double m = lattice_mass(cfg, b.fluid);
        // The lattice rule the scene's capacity check counts with (geometry/lattice.hpp).
        const glm::dvec2 min{double(b.min.x), double(b.min.y)};
        const std::int64_t nx = geometry::lattice_points(double(b.max.x) - double(b.min.x), s);
        const std::int64_t ny = geometry::lattice_points(double(b.max.y) - double(b.min.y), s);
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i) {
                const glm::dvec2 x = geometry::lattice_point(min, i, j, s);
                if (!in_solid(cfg, x)) out.push_back({x, glm::dvec2(b.velocity), m, b.fluid});
            }
    }
    return out;
}

namespace {

// Particles across a hose's nozzle: its width filled at the lattice spacing.
int across_of(const Hose& hose, double s) { return int(geometry::nozzle_slots(double(hose.width), s)); }

// The most particles per second a hose's lattice holds: rows `across` wide one lattice
// spacing apart along the jet, leaving at `speed` (x 0.8 for wcsph: docs/stability.md).
double lattice_rate(const ParticleConfig& cfg, const Hose& hose) {
    if (!(double(hose.speed) > 0.0) || !std::isfinite(double(hose.speed))) return 0.0;
    const double s = cfg.lattice();
    const double share = cfg.solver == ParticleSolver::Wcsph ? 0.8 : 1.0;
    return share * double(hose.speed) * across_of(hose, s) / s;
}

}  // namespace

double hose_rate(const ParticleConfig& cfg, const Hose& hose) {
    const double rate = double(hose.rate);
    if (!(rate > 0.0) || !std::isfinite(rate)) return 0.0;
    // Müller's reference mode emits as asked (scene_warnings still names the hose).
    if (cfg.solver == ParticleSolver::Muller) return rate;
    return std::min(rate, hose_lattice_rate(cfg, hose));
}

double hose_lattice_rate(const ParticleConfig& cfg, const Hose& hose) {
    const double rate = double(hose.rate);
    const double fits = lattice_rate(cfg, hose);
    // Rows up to 1 % closer than the spacing count as fitting (float noise in the scene's
    // numbers; such a stream is harmless): the tolerance scene_warnings uses.
    return rate * (1.0 - kHoseGapTolerance) > fits ? fits : rate;
}

Emitters::Emitters(const ParticleConfig& cfg)
    : cfg_(cfg), burst_done_(cfg.bursts.size(), false) {
    // The first row leaves the nozzle at the first step.
    for (const Hose& h : cfg.hoses) {
        const double rate = hose_rate(cfg, h);
        rate_.push_back(rate);
        hose_front_.push_back(rate > 0.0 ? double(h.speed) * double(h.width) / rate : 0.0);
    }
    for (std::size_t f = 0; f < cfg.fluids.size(); ++f) fluid_mass_.push_back(lattice_mass(cfg, int(f)));
}

std::vector<NewParticle> Emitters::emit(double t, double dt) {
    std::vector<NewParticle> out;
    const double s = cfg_.lattice();
    for (std::size_t k = 0; k < cfg_.hoses.size(); ++k) {
        const Hose& hose = cfg_.hoses[k];
        if (t < double(hose.start) || t >= double(hose.stop) || !(rate_[k] > 0.0)) continue;
        // Rows of `across` particles fill the nozzle's width at the lattice spacing; rows
        // follow each other at `gap` along the jet, so that rate particles leave per second.
        // Rows keep that exact spacing across steps (each step moves the newest row on by
        // speed dt and fills the gap behind it), so no two particles ever start too close.
        // The rate is clamped to what the lattice holds (hose_rate), so gap >= s outside muller.
        const int across = int(geometry::nozzle_slots(double(hose.width), s));
        const double gap = double(hose.speed) * across / rate_[k];
        // A config built in code may hold any non-zero direction: normalised here too.
        const glm::dvec2 dir = glm::normalize(glm::dvec2(hose.direction)), side(-dir.y, dir.x);
        double& front = hose_front_[k];
        front += double(hose.speed) * dt;
        while (front >= gap) {
            front -= gap;
            for (int q = 0; q < across; ++q) {
                const double lateral = ((q + 0.5) / across - 0.5) * double(hose.width);
                out.push_back({glm::dvec2(hose.position) + lateral * side + front * dir, double(hose.speed) * dir,
                               fluid_mass_[std::size_t(hose.fluid)], hose.fluid});
            }
        }
    }
    for (std::size_t k = 0; k < cfg_.bursts.size(); ++k) {
        const Burst& b = cfg_.bursts[k];
        if (burst_done_[k] || double(b.time) > t) continue;
        burst_done_[k] = true;
        // A sunflower (Vogel) spiral: evenly spread points in the disc, no randomness.
        const double golden = kPi * (3.0 - std::sqrt(5.0));
        const double area = kPi * double(b.radius) * double(b.radius) / double(b.count);
        // The lattice rule's mass, scaled to the area each particle of the spiral covers.
        const double m = fluid_mass_[std::size_t(b.fluid)] * area / (s * s);
        for (int q = 0; q < b.count; ++q) {
            const double r = double(b.radius) * std::sqrt((q + 0.5) / b.count), a = q * golden;
            const glm::dvec2 dir(std::cos(a), std::sin(a));
            out.push_back({glm::dvec2(b.position) + r * dir, double(b.speed) * dir + glm::dvec2(b.velocity), m, b.fluid});
        }
    }
    return out;
}

}  // namespace slosh::sph

namespace slosh {

std::vector<HoseClamp> hose_clamps(const ParticleConfig& cfg) {
    std::vector<HoseClamp> out;
    for (std::size_t k = 0; k < cfg.hoses.size(); ++k) {
        const double rate = double(cfg.hoses[k].rate);
        if (!(rate > 0.0) || !std::isfinite(rate)) continue;
        const double allowed = sph::hose_lattice_rate(cfg, cfg.hoses[k]);
        if (allowed < rate) out.push_back({k, cfg.hoses[k].rate, float(allowed), cfg.solver != ParticleSolver::Muller});
    }
    return out;
}

const char* particle_solver_name(ParticleSolver s) {
    switch (s) {
        case ParticleSolver::Dfsph: return "dfsph";
        case ParticleSolver::Pbf: return "pbf";
        case ParticleSolver::Wcsph: return "wcsph";
        case ParticleSolver::Muller: return "muller";
    }
    return "?";
}

const char* density_sum_name(DensitySum d) {
    switch (d) {
        case DensitySum::RestVolume: return "rest_volume";
        case DensitySum::NumberDensity: return "number_density";
        case DensitySum::MassDensity: return "mass_density";
    }
    return "?";
}

}  // namespace slosh
