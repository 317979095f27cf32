#pragma once
// Closed-form solutions the grid fluid is checked against, and helpers to sample them on a
// reference::Grid and measure errors over its fluid cells.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <glm/vec2.hpp>

#include "reference/grid_mac.hpp"
#include "reference/grid_reference.hpp"

namespace slosh::analytic {

// World position of the centre of cell (i, j): ((i − 0.5)h, (j − 0.5)h).
template <class T>
glm::dvec2 cell_centre(const reference::Grid<T>& g, int i, int j) {
    return {(i - 0.5) * double(g.h), (j - 0.5) * double(g.h)};
}

// 2D heat kernel: a Gaussian blob amplitude·exp(−|x − centre|²/(2·s0²)) in free space under
// ∂c/∂t = κ∇²c stays Gaussian, with per-axis variance s² = s0² + 2κt and amplitude
// amplitude·s0²/s² (the integral is conserved).
struct HeatKernel {
    glm::dvec2 centre{0.0};
    double amplitude = 1, s0 = 1, kappa = 0;

    double variance(double t) const { return s0 * s0 + 2 * kappa * t; }
    double peak(double t) const { return amplitude * s0 * s0 / variance(t); }
    double operator()(glm::dvec2 x, double t) const {
        const glm::dvec2 d = x - centre;
        return peak(t) * std::exp(-(d.x * d.x + d.y * d.y) / (2 * variance(t)));
    }
};

// Taylor–Green vortex on [0, L]²: u = U sin(kx) cos(ky), v = −U cos(kx) sin(ky), k = π/L.
// Divergence-free, no normal flow and no shear stress on the walls (free slip), and a steady
// solution of the Euler equations; viscosity ν only makes it decay: the amplitude as
// exp(−2νk²t), the kinetic energy as exp(−4νk²t).
struct TaylorGreen {
    double U = 1, L = 1, nu = 0;

    double k() const { return std::numbers::pi / L; }
    double amplitude(double t) const { return std::exp(-2 * nu * k() * k() * t); }
    double energy_ratio(double t) const { return std::exp(-4 * nu * k() * k() * t); }
    double u(glm::dvec2 x, double t) const {
        return U * amplitude(t) * std::sin(k() * x.x) * std::cos(k() * x.y);
    }
    double v(glm::dvec2 x, double t) const {
        return -U * amplitude(t) * std::cos(k() * x.x) * std::sin(k() * x.y);
    }
};

// A plane holding f(cell centre) on fluid cells and 0 on solid ones.
template <class T, class F>
reference::Plane<T> sample(const reference::Grid<T>& g, F&& f) {
    reference::Plane<T> x(std::size_t(g.cells()), T(0));
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            if (!g.is_solid(i, j)) x[g.idx(i, j)] = T(f(cell_centre(g, i, j)));
    return x;
}

// The MAC layout's faces (reference/grid_mac.hpp): fu at every u face (u(i, j) at (i h, (j − ½)h)),
// fv at every v face (((i − ½)h, j h)), the solid faces 0.
template <class FU, class FV>
std::pair<reference::Plane<double>, reference::Plane<double>> sample_faces(const reference::Grid<double>& g, FU&& fu,
                                                                           FV&& fv) {
    const auto n = std::size_t(g.cells());
    reference::Plane<double> u(n, 0.0), v(n, 0.0);
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            u[c] = fu(glm::dvec2(i * g.h, (j - 0.5) * g.h));
            v[c] = fv(glm::dvec2((i - 0.5) * g.h, j * g.h));
        }
    reference::mac_zero_solid_faces(g, u, v);
    return {u, v};
}

// sqrt(Σ (x − f)²) over fluid cells.
template <class T, class F>
double l2_error(const reference::Grid<T>& g, const reference::Plane<T>& x, F&& f) {
    double sum = 0;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            if (!g.is_solid(i, j)) {
                const double e = double(x[g.idx(i, j)]) - f(cell_centre(g, i, j));
                sum += e * e;
            }
    return std::sqrt(sum);
}

// max |x − f| over fluid cells.
template <class T, class F>
double max_error(const reference::Grid<T>& g, const reference::Plane<T>& x, F&& f) {
    double worst = 0;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            if (!g.is_solid(i, j))
                worst = std::max(worst, std::abs(double(x[g.idx(i, j)]) - f(cell_centre(g, i, j))));
    return worst;
}

}  // namespace slosh::analytic
