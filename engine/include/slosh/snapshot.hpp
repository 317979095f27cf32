#pragma once
// Raw simulation state copied to the host (--dump, tests).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slosh {

// Raw fields of the grid (planes of (W+2)*(H+2) floats, j-major, border ring included).
struct GridSnapshot {
    int width = 0, height = 0;
    std::vector<float> u, v, pressure;
    std::vector<std::vector<float>> dye;
};

// A plane of the grid (Simulation::grid_field, set_grid_field): a velocity component or a
// dye layer.
enum class GridField { U, V, Dye };

// Live particles: one row per particle, columns x, y, vx, vy, mass, fluid, density, pressure.
struct ParticleSnapshot {
    std::size_t count = 0;
    std::vector<float> rows;               // count * 8
    std::vector<std::uint32_t> ids;        // count: each particle's stable id (slosh/exchange.hpp)
    std::vector<float> acceleration;       // count * 2: ax, ay
};

}  // namespace slosh
