#pragma once
// Helpers the grid tests share: planes to and from what GridFluid uploads and downloads,
// random planes, extrema over fluid cells, scene pieces (a dormant force, a splat), and whole
// steps of the GPU grid beside the double reference.
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "reference/grid_reference.hpp"
#include "slosh/scene.hpp"

namespace slosh::test {

class GpuFixture;
using reference::Plane;

// Values uniform in [lo, hi) on the fluid cells (drawn row by row from the bottom), 0 on
// solid ones.
Plane<double> random_plane(const reference::Grid<double>& g, std::mt19937& rng, double lo, double hi);

// The planes one after the other, in float: a field as GridFluid::upload takes it.
std::vector<float> to_float(std::initializer_list<const Plane<double>*> planes);

// Plane `plane` of a downloaded field with `cells` cells per plane, in double.
Plane<double> plane_of(const std::vector<float>& field, int plane, int cells);

// max |gpu − ref| over every cell of plane `plane` of a downloaded field.
double max_diff(const std::vector<float>& gpu, int plane, const Plane<double>& ref);

// Smallest and largest value over the fluid cells; largest |value| over the solid ones.
double fluid_min(const reference::Grid<double>& g, const Plane<double>& x);
double fluid_max(const reference::Grid<double>& g, const Plane<double>& x);
double max_solid_abs(const reference::Grid<double>& g, const Plane<double>& x);
// Largest |value| over the fluid cells.
double fluid_max_abs(const reference::Grid<double>& g, const Plane<double>& x);

// The grid tests' obstacles: the box [0.30, 0.45] x [0.30, 0.55] and the circle of radius 0.12
// round (0.85, 0.6).
std::vector<Obstacle> box_and_circle();

// An emitter that never starts but has a force: the scene has a velocity field and no sources.
Emitter dormant_force();

// A pushing emitter: force (4, 1) m/s^2 over radius 0.08 m at `position`, no dye.
Emitter push_force(glm::vec2 position);

// A grid-only scene `name` of `grid` at dt 0.02 s with one smoke layer (no diffusion) and
// push_force(push) as its only emitter: the stepping scene of the frame-statistics tests.
SceneConfig smoke_scene(std::string name, GridConfig grid, glm::vec2 push);

// The whole-step tests' splat: dye 2 and velocity (-3, 1.5) m/s at (0.7, 0.3), radius 0.08 m, on
// `layer` at `time`.
Splat step_splat(float time, int layer);

// `steps` whole steps of `cfg` at `dt` (step k at time k dt, all in one submission) on the GPU
// grid and on the double reference GridSolver; the GPU's dye and velocity fields downloaded
// after the last.
struct WholeSteps {
    reference::GridSolver<double> ref;
    std::vector<float> dye, vel;
};
WholeSteps step_with_reference(GpuFixture& fixture, const GridConfig& cfg, float dt, int steps);

}  // namespace slosh::test
