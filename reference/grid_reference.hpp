#pragma once
// CPU twin of the grid kernels (docs/kernels.md), written from Stam 2003 and that page,
// independently of the GLSL. Templated on the scalar: double for tests (the reference),
// float for the benchmark's single-thread CPU baseline.
#include <cstdint>
#include <vector>

#include "slosh/scene.hpp"

namespace slosh::reference {

enum class PlaneKind : std::uint8_t { Scalar, U, V };

template <class T>
struct Grid {
    int W = 0, H = 0;
    T h = 1;
    std::vector<std::uint8_t> solid;   // (W+2)*(H+2); border ring always 1
    Grid(int w, int h_cells, T cell);  // border ring solid, interior fluid
    explicit Grid(const GridConfig& cfg); // size, h and obstacles (geometry::solid_mask)
    int stride() const { return W + 2; }
    int cells() const { return (W + 2) * (H + 2); }
    int idx(int i, int j) const { return i + (W + 2) * j; }
    bool is_solid(int i, int j) const { return solid[idx(i, j)] != 0; }
};

template <class T>
using Plane = std::vector<T>;   // (W+2)*(H+2) values, solid cells 0

// All functions leave solid cells at 0 and follow docs/kernels.md exactly.
// Output planes must be distinct objects from the input planes.
template <class T>
void add_source(const Grid<T>& g, Plane<T>& x, glm::dvec2 pos, T radius, T amount);

// Solves (I - a·∇²_h) x = x0 (a = κ·dt/h²) with `iterations` sweeps from x = x0.
template <class T>
void diffuse(const Grid<T>& g, PlaneKind kind, Plane<T>& x, const Plane<T>& x0, T a,
             int iterations, Solver solver);

// Advects one plane: dst = src traced back along the velocity (u, v) over dt. A field of
// several planes (u and v, or dye layers) calls this per plane with the same (u, v).
template <class T>
void advect(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u,
            const Plane<T>& v, T dt);

// The advection knobs of docs/kernels.md "Advection schemes". The default is Stam's: the
// overload below with it is exactly advect() above.
struct AdvectScheme {
    Advection advection = Advection::SemiLagrangian;
    Interpolation interpolation = Interpolation::Linear;
    Backtrace backtrace = Backtrace::Euler;
};

// `kind` is the plane's: a solid tap of the schemes' interpolant takes the boundary rule's ghost
// (the normal component reflected), docs/kernels.md "Advection near solids".
template <class T>
void advect(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u,
            const Plane<T>& v, T dt, const AdvectScheme& scheme, PlaneKind kind = PlaneKind::Scalar);

// The boundary rule's ghost at lattice point (i, j) from its kept neighbours (docs/kernels.md
// "Advection near solids"), on cells or on MAC faces alike: the mean over the kept edge
// neighbours, an x neighbour's value times sx and a y neighbour's times sy (-1: the component
// normal to that face, reflected); with none, over the kept diagonal neighbours times sx sy; 0
// with neither. The sums run in ghost_fill.comp's order (-x, +x, -y, +y; then (-1,-1), (+1,-1),
// (-1,+1), (+1,+1)).
template <class T, class Kept, class Value>
T ghost_mean(int i, int j, T sx, T sy, Kept kept, Value value) {
    T sum = 0;
    int n = 0;
    const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k)
        if (kept(i + di[k], j + dj[k])) sum += (k < 2 ? sx : sy) * value(i + di[k], j + dj[k]), ++n;
    if (n > 0) return sum / T(n);
    for (int dy : {-1, 1})
        for (int dx : {-1, 1})
            if (kept(i + dx, j + dy)) sum += sx * sy * value(i + dx, j + dy), ++n;
    return n > 0 ? sum / T(n) : T(0);
}

// The value the sharper schemes' interpolant reads at cell (i, j): its own at a fluid cell, the
// boundary rule's ghost at a solid one (the mean over its fluid edge neighbours, the component
// normal to the shared face reflected; else over its fluid diagonal neighbours, reflected
// across both; 0 with neither). docs/kernels.md "Advection near solids".
template <class T>
T ghost_value(const Grid<T>& g, PlaneKind kind, const Plane<T>& x, int i, int j);

// src sampled at the point (x, y) in cell units (cell i's centre at x = i): bilinear over the
// fluid taps (renormalised), or monotone cubic when its 4x4 taps are all fluid.
template <class T>
T sample(const Grid<T>& g, const Plane<T>& src, T x, T y, Interpolation interpolation);

// The monotone cubic's 1D piece (docs/kernels.md "Monotone cubic"): the Hermite cubic between
// f1 (t = 0) and f2 (t = 1) with Fritsch-Carlson limited slopes from f0 and f3. sample() above
// and the MAC reference (grid_mac.hpp) apply it along rows, then down the column.
template <class T>
T monotone_hermite(T f0, T f1, T f2, T f3, T t);

// The conservative correction: x scaled so that its fluid sum is `total` (when both the sum
// and the total are > 0; otherwise x is left as it is).
template <class T>
void conserve_total(const Grid<T>& g, Plane<T>& x, T total);

template <class T>
void divergence(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, Plane<T>& div);

// p starts at 0 (Stam), or from its own contents when `warm`.
template <class T>
void pressure_solve(const Grid<T>& g, const Plane<T>& div, Plane<T>& p, int iterations,
                    Solver solver, bool warm = false);

// ‖div − ∇²p‖ / ‖div‖ over the fluid cells, in double (Stam's Laplacian with Neumann ghosts;
// 0 when div is 0): grid.pressure_tolerance's measure.
template <class T>
double pressure_residual_ratio(const Grid<T>& g, const Plane<T>& p, const Plane<T>& div);

// grid.pressure_tolerance's solve (docs/kernels.md "Residual stop"): at most `cap` sweeps
// (V-cycles with multigrid) from p = 0 (or the given p when warm), the ratio above checked
// after every kPressureCheckSweeps sweeps (every cycle) short of the cap; stops at the first
// check at or below `tolerance`. Returns the sweeps or cycles used.
template <class T>
int pressure_solve_to_tolerance(const Grid<T>& g, const Plane<T>& div, Plane<T>& p, int cap, Solver solver,
                                double tolerance, bool warm = false);

template <class T>
void subtract_gradient(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& p);

// With `warm`, the pressure solve starts from *warm and leaves its result there.
template <class T>
void project(const Grid<T>& g, Plane<T>& u, Plane<T>& v, int iterations, Solver solver,
             Plane<T>* warm = nullptr);

// Stam's vel_step without sources: diffuse(u, v; viscosity) -> project -> advect(u, v by
// the pre-advection u, v) -> project. Diffusion is skipped when viscosity is 0.
// VelocityStep::Reflection (Zehnder et al. 2018): diffuse -> u_h = advect(u by u, dt/2) ->
// u^ = project(u_h) -> u_r = 2 u^ - u_h -> advect(u_r by u^, dt/2) -> project.
template <class T>
void vel_step(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T viscosity, T dt,
              int diffusion_iterations, int pressure_iterations, Solver solver,
              Plane<T>* warm_first = nullptr, Plane<T>* warm_second = nullptr,
              const AdvectScheme& scheme = {}, VelocityStep step = VelocityStep::Stam);

// Stam's dens_step without sources for one dye plane: diffuse (skipped when diffusion is 0),
// then, when `moving`, advect by (u, v).
template <class T>
void dens_step(const Grid<T>& g, Plane<T>& x, const Plane<T>& u, const Plane<T>& v,
               T diffusion, T dt, int diffusion_iterations, Solver solver, bool moving,
               const AdvectScheme& scheme = {}, bool conserve = false);

// A whole Stam step on a scene's grid (sources, velocity step, density step) as
// docs/kernels.md "The steps" orders it. Holds its own fields. With "layout": "mac" u and v
// hold the faces (grid_mac.hpp) and the step is grid_mac.hpp's: face sources, mac_vel_step,
// mac_dens_step per layer.
template <class T>
class GridSolver {
public:
    GridSolver(const GridConfig& cfg, T dt);
    void step();                 // one time step; advances time by dt
    T time() const { return t_; }
    const Grid<T>& grid() const { return g_; }
    Plane<T> u, v;
    std::vector<Plane<T>> dye;   // one per layer
    Plane<T> pressure[2];        // each projection's last pressure (warm start only)
private:
    void add_sources(glm::vec2 pos, float radius, int layer, T amount, glm::dvec2 velocity);

    GridConfig cfg_;
    Grid<T> g_;
    bool moving_;                // cfg.has_velocity(): velocity step and dye advection run
    T dt_, t_ = 0;
    long steps_ = 0;             // t = steps·dt, not a running sum, so splat times don't drift
    std::vector<bool> splat_done_;
};

// Over the fluid cells: the L2 norm sqrt(Σ x²), and the sum.
template <class T>
T fluid_norm(const Grid<T>& g, const Plane<T>& x);
template <class T>
T fluid_sum(const Grid<T>& g, const Plane<T>& x);

}  // namespace slosh::reference
