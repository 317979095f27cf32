#pragma once
// CPU twin of the staggered (MAC) layout's kernels (docs/kernels.md "MAC layout"; Harlow &
// Welch 1965, Bridson's "Fluid Simulation for Computer Graphics" ch. 2-5), written from that page,
// independently of the GLSL. Velocity planes hold faces in the (W+2)x(H+2) storage of
// grid_reference.hpp: u(i, j) is cell (i, j)'s east face, at (i + 1/2, j) in cell units (cell
// centres at integers), v(i, j) its north face, at (i, j + 1/2). A face is solid when either of
// its two cells is; solid faces hold 0 (zero normal velocity).
#include "reference/grid_reference.hpp"

namespace slosh::reference {

// axis 0: u faces, 1: v faces.
template <class T>
bool mac_face_solid(const Grid<T>& g, int axis, int i, int j);

// Sets every solid face of (u, v) to 0 (what GridFluid::upload does in the MAC layout).
template <class T>
void mac_zero_solid_faces(const Grid<T>& g, Plane<T>& u, Plane<T>& v);

// div = (u(i,j) - u(i-1,j) + v(i,j) - v(i,j-1)) / h on the fluid cells.
template <class T>
void mac_divergence(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, Plane<T>& div);

// Each fluid face loses the pressure difference across it over h.
template <class T>
void mac_subtract_gradient(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& p);

// divergence, pressure_solve (the 5-point Neumann Laplacian, grid_reference.hpp) and gradient;
// with rounds > 1 (grid.pressure_refinements) then rounds - 1 times: divergence, a solve of the
// correction e from 0 with the same iterations, its gradient, p += e (p: *warm when given).
template <class T>
void mac_project(const Grid<T>& g, Plane<T>& u, Plane<T>& v, int iterations, Solver solver,
                 Plane<T>* warm = nullptr, int rounds = 1);

// (I - a lap) x = x0 on face plane `axis`: the 5-point stencil over the face grid, normal
// neighbours read as they are (a solid one holds 0), a solid tangential neighbour a Neumann
// ghost (x_c). `iterations` Jacobi sweeps or red-black Gauss-Seidel sweeps from x = x0.
template <class T>
void mac_diffuse(const Grid<T>& g, int axis, Plane<T>& x, const Plane<T>& x0, T a, int iterations, Solver solver);

// The velocity at a point in cell units: each face plane sampled bilinearly at the point (the
// face range [0, W] x [1, H] for u, [1, W] x [0, H] for v clamped; taps inside solids, both cells
// solid, dropped and the weights renormalised; `fallback` per component where none is left).
template <class T>
std::pair<T, T> mac_velocity_at(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, T x, T y,
                                std::pair<T, T> fallback = {T(0), T(0)});

// Advection with MAC velocity (u, v) by one of grid_reference.hpp's schemes, bilinear or
// monotone cubic (the advected plane only; the trace's velocity is mac_velocity_at's bilinear):
// a cell-centred plane (dye) traced from the cell centres, or the face planes themselves. The
// cubic reads the 4x4 taps on the plane's own lattice (cells [0, W+1] x [0, H+1], faces
// [0, W] x [0, H]) and falls back to the bilinear when they leave it or one is dropped (a solid
// cell, a face inside the solids).
template <class T>
void mac_advect_scalar(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u, const Plane<T>& v,
                       T dt, const AdvectScheme& scheme = {});
template <class T>
void mac_advect_velocity(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T dt, const AdvectScheme& scheme = {});
// The face planes (su, sv) traced by the faces (bu, bv) into (u, v) (the reflection step's
// second half: the reflected field carried by the projected one).
template <class T>
void mac_advect_velocity_by(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& su, const Plane<T>& sv,
                            const Plane<T>& bu, const Plane<T>& bv, T dt, const AdvectScheme& scheme = {});

// A source's velocity on the faces: each fluid face within 3r gains dv exp(-d^2/r^2), d from
// the face's own position.
template <class T>
void mac_add_velocity_source(const Grid<T>& g, Plane<T>& u, Plane<T>& v, glm::dvec2 pos, T radius, glm::dvec2 dv);

// Stam's vel_step on the faces: diffuse (when viscosity > 0) -> project -> advect -> project,
// each projection in `rounds` rounds (grid.pressure_refinements, mac_project); with
// VelocityStep::Reflection the advection-reflection split (vel_step in grid_reference.hpp).
template <class T>
void mac_vel_step(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T viscosity, T dt, int diffusion_iterations,
                  int pressure_iterations, Solver solver, Plane<T>* warm_first = nullptr,
                  Plane<T>* warm_second = nullptr, const AdvectScheme& scheme = {}, int rounds = 1, VelocityStep step = VelocityStep::Stam);

// Stam's dens_step on the MAC layout for one dye plane: diffuse (the cell Laplacian,
// grid_reference.hpp's diffuse; skipped when diffusion is 0), then, when `moving`, advect by the
// faces (mac_advect_scalar) and, when `conserve`, rescale to the pre-advection fluid sum.
template <class T>
void mac_dens_step(const Grid<T>& g, Plane<T>& x, const Plane<T>& u, const Plane<T>& v, T diffusion, T dt,
                   int diffusion_iterations, Solver solver, bool moving, const AdvectScheme& scheme = {},
                   bool conserve = false);

// The kinetic energy's sum of squares over the fluid faces (u^2 + v^2), for decay checks.
template <class T>
T mac_face_norm(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v);

}  // namespace slosh::reference
