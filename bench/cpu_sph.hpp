#pragma once
// The SPH substep on one CPU core, in float: the benchmark's CPU baseline ("the same
// algorithm on one core", `slosh-bench sph`). Same maths and pass order as the GPU kernels
// (docs/kernels.md "Particle fluid"): bin into a uniform cell list of cell size h by
// counting sort, density with the scene's equation of state, forces (pressure, viscosity,
// surface and interface tension when enabled), semi-implicit Euler with obstacles, walls and
// kill zones.
//
// Plain and efficient: structure of arrays, a counting sort every substep, then the particle
// data gathered into cell order so the neighbour loops read contiguous memory. The 3 cells
// of one neighbour row are adjacent in that order, so each row is one contiguous range. Sums
// over j run in the GPU's order (cells row by row, indices ascending within a cell).
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/scene.hpp"
#include "sph/emission.hpp"

namespace slosh::bench {

class CpuSph {
public:
    CpuSph(const ParticleConfig& cfg, glm::vec2 domain);

    // Appends particles (slots in order); m == 0 marks a dead slot.
    void add(const std::vector<sph::NewParticle>& particles);

    // bin -> density -> forces -> integrate.
    void substep(float dt);
    void bin();
    void density();
    void forces();
    void integrate(float dt);

    std::size_t size() const { return x.size(); }
    glm::ivec2 cells() const { return cells_; }

    // Per particle slot (identity order, as the GPU buffers).
    std::vector<glm::vec2> x, v, a;
    std::vector<float> m, rho, p;
    std::vector<std::uint32_t> fluid;
    // Largest |v| and |a| seen by the last integrate (for the adaptive rule).
    float max_speed = 0, max_accel = 0;

private:
    std::uint32_t cell_of(glm::vec2 pos) const;

    ParticleConfig cfg_;
    glm::vec2 domain_;
    glm::ivec2 cells_{1, 1};
    float h_, h2_, poly6_, grad_poly6_, lap_poly6_, grad_spiky_, lap_visc_, skin_;
    bool surface_ = false, interface_ = false, viscous_ = false;
    std::vector<float> rest_density_, stiffness_, viscosity_, surface_tension_, interface_color_;

    // Neighbour grid and the gathered (cell-ordered) copies.
    std::vector<std::uint32_t> cell_, cell_start_, sorted_;   // cell_start_ has cells + 1 entries
    std::vector<glm::vec2> sx_, sv_;
    std::vector<float> sm_, srho_, sp_, svisc_, scolor_;
    std::vector<std::uint32_t> sfluid_;
};

}  // namespace slosh::bench
