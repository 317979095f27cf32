#include "sph/emission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "geometry/lattice.hpp"
#include "sph/kernels.hpp"

namespace slosh::sph {

namespace {
constexpr double kPi = std::numbers::pi;
}

std::vector<NewParticle> block_particles(const ParticleConfig& cfg) {
    std::vector<NewParticle> out;
    const double s = cfg.lattice();
    for (const Block& b : cfg.blocks) {
        const double m = lattice_mass(cfg.fluids[std::size_t(b.fluid)].rest_density, s, cfg.h);
        // The lattice rule the scene's capacity check counts with (geometry/lattice.hpp).
        const glm::dvec2 min{double(b.min.x), double(b.min.y)};
        const std::int64_t nx = geometry::lattice_points(double(b.max.x) - double(b.min.x), s);
        const std::int64_t ny = geometry::lattice_points(double(b.max.y) - double(b.min.y), s);
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i)
                out.push_back({geometry::lattice_point(min, i, j, s), glm::dvec2(b.velocity), m, b.fluid});
    }
    return out;
}

Emitters::Emitters(const ParticleConfig& cfg)
    : cfg_(cfg), burst_done_(cfg.bursts.size(), false) {
    // The first row leaves the nozzle at the first step.
    for (const Hose& h : cfg.hoses) hose_front_.push_back(double(h.speed) * double(h.width) / double(h.rate));
    for (const FluidType& f : cfg.fluids) fluid_mass_.push_back(lattice_mass(f.rest_density, cfg.lattice(), cfg.h));
}

std::vector<NewParticle> Emitters::emit(double t, double dt) {
    std::vector<NewParticle> out;
    const double s = cfg_.lattice();
    for (std::size_t k = 0; k < cfg_.hoses.size(); ++k) {
        const Hose& hose = cfg_.hoses[k];
        if (t < double(hose.start) || t >= double(hose.stop)) continue;
        // Rows of `across` particles fill the nozzle's width at the lattice spacing; rows
        // follow each other at `gap` along the jet, so that rate particles leave per second.
        // Rows keep that exact spacing across steps (each step moves the newest row on by
        // speed dt and fills the gap behind it), so no two particles ever start too close.
        const int across = int(geometry::nozzle_slots(double(hose.width), s));
        const double gap = double(hose.speed) * across / double(hose.rate);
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
