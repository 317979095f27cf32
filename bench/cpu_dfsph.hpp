#pragma once
// The divergence-free solver (particles.solver "dfsph") on one CPU core, in float: the CPU
// baseline of the large-step solver (issue 9's cost target, `slosh-bench sph --dam-front`).
// The maths and pass order of docs/kernels.md "DFSPH", as the GPU runs it and as
// reference::sph::dfsph_substep writes it in double: per substep, gravity and Morris's
// viscosity, the warm-started density solve (K Jacobi iterations, relaxation omega, kappa >= 0),
// the move and the solid clamp, the neighbour lists with theta and D at the new positions, the
// divergence solve, XSPH and Coulomb wall friction against the substep's boundary impulse. The
// boundary particles are the engine's (sph::boundary_particles), still.
//
// Plain and efficient: structure of arrays; fluid and boundary particles binned into one
// uniform cell list of cell size h by counting sort; each particle's neighbours (index, kernel
// gradient, kernel value) stored once per list build in flat arrays and reused by every
// iteration of both solves, as the GPU's neighbour lists are. Particles keep their slots (no
// reordering: a dam break's lattice order stays local enough over its first second).
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/scene.hpp"
#include "sph/boundary.hpp"
#include "sph/emission.hpp"

namespace slosh::bench {

class CpuDfsph {
public:
    CpuDfsph(const ParticleConfig& cfg, glm::vec2 domain, const sph::BoundaryParticles& boundary);

    // Appends particles (slots in order): rest volume m / rho0, theta 1, kappa 0.
    void add(const std::vector<sph::NewParticle>& particles);
    void substep(float dt);

    std::size_t size() const { return x.size(); }
    // Largest |v| over the particles now (the step rule's speed).
    float max_speed() const;

    // Per particle slot.
    std::vector<glm::vec2> x, v;
    std::vector<float> m, V0, theta, D, kappa, kappa_v;
    std::vector<std::uint32_t> fluid;

private:
    void lists();
    void solve(bool divergence, float dt);
    void apply(const std::vector<float>& k, float dt);
    float divergence(std::size_t i) const;
    float W(float r) const;
    float dW(float r) const;   // dW/dr
    void clamp(glm::vec2& xi, glm::vec2& vi) const;

    ParticleConfig cfg_;
    glm::vec2 domain_;
    float h_, h2_, sigma_, skin_, eta2_, d_floor_;
    bool wendland_ = false, viscous_ = false;
    // The paper's knobs as the engine sets them (reference::sph::DfsphParams's defaults).
    float omega_ = 0.5f, gamma_ = 1.0f, theta_free_ = 0.95f;
    std::vector<float> rest_density_, viscosity_;

    // Boundary particles.
    std::vector<glm::vec2> bx_, bv_;
    std::vector<float> bV_;

    // The cell list over the domain and the boundary layers around it.
    glm::vec2 origin_{0.0f};
    glm::ivec2 cells_{1, 1};
    std::vector<std::uint32_t> cell_start_, cell_fill_, sorted_;   // sorted_: fluid slots, boundary as n + b

    // Neighbours of particle i: fluid [nf_start_[i], nf_start_[i + 1]), boundary likewise.
    std::vector<std::uint32_t> nf_start_, nf_j_, nb_start_, nb_b_;
    std::vector<glm::vec2> nf_g_, nb_g_;
    std::vector<float> nf_w_, nb_w_;
    bool valid_ = false;

    std::vector<glm::vec2> dv_wall_, scratch_v_;
    std::vector<float> dk_;
};

}  // namespace slosh::bench
