// The MAC reference (reference/grid_mac.hpp) against the properties the layout is built on, in
// double on the CPU: the compact divergence is minus the adjoint of the compact gradient, and a
// converged projection leaves the divergence at the double floor.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "reference/grid_mac.hpp"

using namespace slosh;
using reference::Plane;

namespace {

reference::Grid<double> grid_with_box() {
    GridConfig cfg;
    cfg.width = 20;
    cfg.height = 16;
    Obstacle box;
    box.min = {0.3f, 0.25f};
    box.max = {0.55f, 0.6f};
    cfg.obstacles = {box};
    return reference::Grid<double>(cfg);
}

Plane<double> random_values(const reference::Grid<double>& g, std::mt19937& rng) {
    std::uniform_real_distribution<double> d(-1, 1);
    Plane<double> x(std::size_t(g.cells()));
    for (double& v : x) v = d(rng);
    return x;
}

}  // namespace

TEST_CASE("mac reference: the divergence is minus the adjoint of the gradient, solid faces included", "[unit][grid][mac]") {
    // sum_cells p div(u) h^2 = -sum_faces u grad(p) h^2 for u with zero solid faces: the
    // discrete integration by parts that makes div grad the (negative definite) Laplacian.
    const reference::Grid<double> g = grid_with_box();
    std::mt19937 rng(3);
    Plane<double> u = random_values(g, rng), v = random_values(g, rng), p = random_values(g, rng);
    reference::mac_zero_solid_faces(g, u, v);
    for (int c = 0; c < g.cells(); ++c)
        if (g.solid[std::size_t(c)]) p[std::size_t(c)] = 0;
    Plane<double> div;
    reference::mac_divergence(g, u, v, div);
    double lhs = 0;
    for (int c = 0; c < g.cells(); ++c) lhs += p[std::size_t(c)] * div[std::size_t(c)];
    // grad p on the fluid faces: subtract it from zero faces and read it back.
    const auto n = std::size_t(g.cells());
    Plane<double> gx(n, 0.0), gy(n, 0.0);
    reference::mac_subtract_gradient(g, gx, gy, p);   // gx = -dp/dx on fluid faces
    double rhs = 0;
    for (std::size_t c = 0; c < n; ++c) rhs += u[c] * gx[c] + v[c] * gy[c];
    CHECK(std::abs(lhs) > 1.0);
    CHECK(std::abs(lhs - rhs) < 1e-9 * std::abs(lhs));
}

TEST_CASE("mac reference: a converged projection leaves the divergence at the double floor", "[unit][grid][mac]") {
    const reference::Grid<double> g = grid_with_box();
    std::mt19937 rng(9);
    Plane<double> u = random_values(g, rng), v = random_values(g, rng);
    reference::mac_zero_solid_faces(g, u, v);
    Plane<double> before, after;
    reference::mac_divergence(g, u, v, before);
    reference::mac_project(g, u, v, 30, Solver::Multigrid);
    reference::mac_divergence(g, u, v, after);
    double b = 0, a = 0;
    for (std::size_t c = 0; c < before.size(); ++c) {
        b = std::max(b, std::abs(before[c]));
        a = std::max(a, std::abs(after[c]));
    }
    INFO("max |div| after / before = " << a / b);
    CHECK(a / b < 1e-11);
}
