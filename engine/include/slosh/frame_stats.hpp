#pragma once
// Per-frame statistics (SimulationOptions::frame_stats): computed on the GPU at the end of each
// frame by small reduction passes into the frame's readback memory, delivered once the frame
// has retired (Simulation::take_frame_stats), with no wait of their own. The reductions run in
// a fixed order, so the same scene, seed and device give the same numbers.
#include <cstdint>
#include <vector>

namespace slosh {

struct FrameStats {
    int frame = 0;
    double time = 0;                 // simulated seconds at the end of the frame
    double dt = 0;                   // seconds per step (time.dt / 2^halvings, Simulation::set_time_refinement)
    int steps = 0;                   // steps in the frame (time.steps_per_frame x 2^halvings)
    int substeps = 0;                // particle substeps over the frame's steps; 0 without particles
    // Particles (empty / 0 without a particle system), over live particles at the frame's end:
    std::uint32_t particles_alive = 0;
    std::vector<double> fluid_mass;                // per fluid (particles.fluids order): kg per unit depth
    std::vector<std::uint32_t> fluid_particles;    // per fluid: how many
    float particle_max_speed = 0;                  // m/s
    // Grid (empty / 0 without a grid):
    std::vector<double> dye_total;   // per layer: the dye integrated over the fluid cells,
                                     // concentration x m^2 (sum x h^2), the amount take_dye /
                                     // deposit_dye and the player count in
    float grid_max_speed = 0;        // m/s, max |u| over the fluid cells (0 when nothing moves it)
    // The grid's pressure solves over the frame's steps (two per step with velocity: after
    // diffusion and after advection): how many, and the sweeps (jacobi, redblack) or V-cycles
    // (multigrid) they used in all (every round of grid.pressure_refinements). With grid.pressure_tolerance > 0 each solve counts what it
    // used before its residual check stopped it (the GPU's own record), and pressure_converged
    // how many stopped short of the cap; without, every solve uses the fixed count and
    // pressure_converged is 0.
    int pressure_solves = 0;
    int pressure_iterations = 0;
    int pressure_converged = 0;
    // GPU time of the whole frame from timestamps (SimulationOptions::profile); < 0 without.
    double gpu_ms = -1;
};

}  // namespace slosh
