#pragma once
// Boundary particles of the incompressible solvers (Akinci et al. 2012; docs/kernels.md
// "Boundary particles"): ceil(h/s) layers continuing the fluid's lattice outside the domain
// walls and inside every obstacle, each with the lattice rest volume scaled by the area it
// stands for. They count in the density and push with the wall factor; an obstacle's own
// particles move with it and carry its velocity. Input preparation: the engine and the CPU
// reference and baselines place them with the same code.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/scene.hpp"

namespace slosh::sph {

struct BoundaryParticles {
    std::vector<glm::vec2> x, v;   // position, velocity
    std::vector<float> V;          // rest volume
    // Obstacle k's particles are [begin[k], begin[k + 1]); the walls' come first, [0, begin[0]).
    std::vector<std::uint32_t> begin;
    std::size_t size() const { return x.size(); }
};

// Layers of boundary particles for kernel support h and spacing s: ceil(h / s).
int boundary_layers(const ParticleConfig& cfg);

// The domain walls and every obstacle of the configuration, still.
BoundaryParticles boundary_particles(const ParticleConfig& cfg, glm::vec2 domain);

// Obstacle `k`'s particles for the obstacle now at `where` (the same shape kind) moving at
// `velocity`: as many as for its original shape, stretched to the new one, written over its
// range of `b`.
void place_obstacle(const ParticleConfig& cfg, std::size_t k, const Obstacle& where, glm::vec2 velocity,
                    BoundaryParticles& b);

}  // namespace slosh::sph
