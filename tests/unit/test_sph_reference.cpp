// Tests of the CPU SPH reference itself (engine/reference/sph_reference.*, docs/kernels.md
// "Particle fluid"): kernel normalisations, neighbour search, momentum conservation, the
// lattice rest state, the integrator and boundaries, and a small dam break. The GPU particle
// kernels are compared against this reference, so it has to be right on its own terms first.
// Every assertion states its tolerance and why next to it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include <catch2/catch.hpp>

#include "reference/sph_reference.hpp"
#include "support/sph.hpp"

using namespace slosh;
using namespace slosh::reference::sph;
using slosh::test::fluid;

namespace {

const double kPi = std::numbers::pi;

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

// Composite Simpson on [0, h] with n (even) intervals.
template <class F>
double simpson(F f, double h, int n) {
    const double dr = h / n;
    double s = f(0.0) + f(h);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(k * dr);
    return s * dr / 3.0;
}

// Midpoint rule over the square [-h, h]^2 with n x n cells.
template <class F>
double midpoint2d(F f, double h, int n) {
    const double dx = 2.0 * h / n;
    double s = 0.0;
    for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) s += f(glm::dvec2{-h + (a + 0.5) * dx, -h + (b + 0.5) * dx});
    return s * dx * dx;
}

ParticleConfig one_fluid_config() {
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.fluids = {fluid("water", 1000.0, 200.0, 1.0)};
    return cfg;
}

bool finite(glm::dvec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

// --- (a) kernels -------------------------------------------------------------------------------

TEST_CASE("SPH kernels: 2D normalisations by radial quadrature", "[reference][sph]") {
    const double h = 0.04;
    const Kernels W{h};
    const int n = 20000;
    // The integrands are polynomials in r of degree <= 7, so composite Simpson with 20000
    // intervals is exact to round-off (~1e-15); 1e-10 still catches any wrong constant
    // (e.g. the papers' 3D 315/(64 pi h^9) is off by orders of magnitude).
    const double tol = 1e-10;

    // integral W dA = 2 pi int_0^h W(r) r dr = 1.
    const double poly6 = 2.0 * kPi * simpson([&](double r) { return W.poly6(r) * r; }, h, n);
    const double spiky = 2.0 * kPi * simpson([&](double r) { return W.spiky(r) * r; }, h, n);

    // -integral x dW/dx dA = -pi int_0^h r^2 (dW/dx at (r, 0)) dr = 1 (from the vector gradients).
    auto moment = [&](auto grad) {
        return -kPi * simpson([&](double r) { return r * r * grad(glm::dvec2{r, 0.0}).x; }, h, n);
    };
    const double grad6 = moment([&](glm::dvec2 d) { return W.grad_poly6(d); });
    const double grads = moment([&](glm::dvec2 d) { return W.grad_spiky(d); });

    // pi int_0^h r^3 lapW_visc dr = 2.
    const double visc = kPi * simpson([&](double r) { return r * r * r * W.lap_visc(r); }, h, n);

    INFO("errors: poly6 " << poly6 - 1.0 << ", spiky " << spiky - 1.0 << ", grad poly6 " << grad6 - 1.0
                          << ", grad spiky " << grads - 1.0 << ", lap visc " << visc - 2.0);
    CHECK(std::abs(poly6 - 1.0) < tol);
    CHECK(std::abs(spiky - 1.0) < tol);
    CHECK(std::abs(grad6 - 1.0) < tol);
    CHECK(std::abs(grads - 1.0) < tol);
    CHECK(std::abs(visc - 2.0) < tol);

    // All vanish outside the support.
    CHECK(W.poly6(1.0001 * h) == 0.0);
    CHECK(W.spiky(1.0001 * h) == 0.0);
    CHECK(W.lap_poly6(1.0001 * h) == 0.0);
    CHECK(W.lap_visc(1.0001 * h) == 0.0);
    CHECK(W.grad_poly6({1.0001 * h, 0.0}) == glm::dvec2{0.0, 0.0});
    CHECK(W.grad_spiky({0.0, 1.0001 * h}) == glm::dvec2{0.0, 0.0});
    CHECK(W.grad_spiky({0.0, 0.0}) == glm::dvec2{0.0, 0.0});   // spec: 0 at r = 0
}

TEST_CASE("SPH kernels: 2D normalisations by Cartesian quadrature", "[reference][sph]") {
    const double h = 0.04;
    const Kernels W{h};
    const int n = 1000;
    // Midpoint rule on a 1000^2 grid over [-h, h]^2; the integrands are not smooth at r = h
    // (and |grad W_spiky| has a cusp at 0), measured errors <= 5.2e-9; 1e-6 is the tolerance
    // and still catches a wrong constant or sign.
    const double tol = 1e-6;
    auto len = [](glm::dvec2 d) { return glm::length(d); };
    const double poly6 = midpoint2d([&](glm::dvec2 d) { return W.poly6(len(d)); }, h, n);
    const double spiky = midpoint2d([&](glm::dvec2 d) { return W.spiky(len(d)); }, h, n);
    INFO("errors: poly6 " << poly6 - 1.0 << ", spiky " << spiky - 1.0);
    CHECK(std::abs(poly6 - 1.0) < tol);
    CHECK(std::abs(spiky - 1.0) < tol);
    // -int x dW/dx dA = -int y dW/dy dA = 1 and int x dW/dy dA = 0, for both gradients.
    for (int which = 0; which < 2; ++which) {
        auto grad = [&](glm::dvec2 d) { return which == 0 ? W.grad_poly6(d) : W.grad_spiky(d); };
        const double xx = -midpoint2d([&](glm::dvec2 d) { return d.x * grad(d).x; }, h, n);
        const double yy = -midpoint2d([&](glm::dvec2 d) { return d.y * grad(d).y; }, h, n);
        const double xy = midpoint2d([&](glm::dvec2 d) { return d.x * grad(d).y; }, h, n);
        INFO((which == 0 ? "grad poly6" : "grad spiky") << " errors: xx " << xx - 1.0 << ", yy " << yy - 1.0 << ", xy " << xy);
        CHECK(std::abs(xx - 1.0) < tol);
        CHECK(std::abs(yy - 1.0) < tol);
        CHECK(std::abs(xy) < tol);
    }
    // The poly6 Laplacian integrates to 0 (divergence theorem, grad W = 0 on r = h); in units
    // of 1/h^2, the scale of lapW.
    const double lap6 = midpoint2d([&](glm::dvec2 d) { return W.lap_poly6(len(d)); }, h, n) * h * h;
    INFO("int lap poly6 dA * h^2 = " << lap6);
    CHECK(std::abs(lap6) < 1e-5);   // measured 4.4e-7 (lapW jumps at r = h: first-order error)
}

TEST_CASE("SPH kernels: lattice Laplacian of x^2 with the viscosity kernel is 2", "[reference][sph]") {
    const double h = 0.04;
    const Kernels W{h};
    const glm::dvec2 xi{0.3, -0.2};
    auto estimate = [&](int per_h) {
        // sum_j V_j (f_j - f_i) lapW_visc(r_ij), f = x^2, lattice of spacing s centred on x_i.
        const double s = h / per_h;
        double sum = 0.0;
        for (int b = -per_h; b <= per_h; ++b)
            for (int a = -per_h; a <= per_h; ++a) {
                const glm::dvec2 xj = xi + glm::dvec2{a * s, b * s};
                const double r = glm::length(xj - xi);
                if (r <= h) sum += s * s * (xj.x * xj.x - xi.x * xi.x) * W.lap_visc(r);
            }
        return sum;
    };
    const double coarse = std::abs(estimate(25) - 2.0), fine = std::abs(estimate(200) - 2.0);
    INFO("error at s = h/25: " << coarse << ", at s = h/200: " << fine);
    // A lattice sum of a function with a kink at r = h (measured 5.5e-4 at h/25, 2.5e-6 at
    // h/200): 1e-4 at h/200 is the stated tolerance; and the estimate must converge.
    CHECK(fine < 1e-4);
    CHECK(fine < coarse);
}

TEST_CASE("SPH kernels: Laplacian and gradients match finite differences", "[reference][sph]") {
    const double h = 0.04;
    const Kernels W{h};
    const double eps = 1e-4 * h;
    auto w6 = [&](glm::dvec2 x) { return W.poly6(glm::length(x)); };
    auto wsp = [&](glm::dvec2 x) { return W.spiky(glm::length(x)); };
    const glm::dvec2 ex{eps, 0.0}, ey{0.0, eps};
    // Central differences: truncation O(eps^2) ~ 1e-8 relative, round-off ~1e-16 W / eps^2
    // ~ 1e-8 of |lapW(0)| = 48/(pi h^4); 1e-5 relative is the tolerance.
    const double lap_scale = 48.0 / (kPi * std::pow(h, 4));
    const double grad_scale = 30.0 / (kPi * std::pow(h, 3));
    for (double q : {0.0, 0.2, 0.45, 0.577, 0.8, 0.95}) {
        for (glm::dvec2 dir : {glm::dvec2{1.0, 0.0}, glm::dvec2{0.6, 0.8}, glm::dvec2{-0.28, 0.96}}) {
            const glm::dvec2 x = q * h * dir;
            const double fd = (w6(x + ex) + w6(x - ex) + w6(x + ey) + w6(x - ey) - 4.0 * w6(x)) / (eps * eps);
            INFO("r/h = " << q);
            CHECK(std::abs(W.lap_poly6(q * h) - fd) < 1e-5 * lap_scale);
            if (q == 0.0) continue;   // the spiky gradient has a cusp at 0
            const glm::dvec2 g6{(w6(x + ex) - w6(x - ex)) / (2 * eps), (w6(x + ey) - w6(x - ey)) / (2 * eps)};
            const glm::dvec2 gs{(wsp(x + ex) - wsp(x - ex)) / (2 * eps), (wsp(x + ey) - wsp(x - ey)) / (2 * eps)};
            CHECK(glm::length(W.grad_poly6(x) - g6) < 1e-5 * grad_scale);
            CHECK(glm::length(W.grad_spiky(x) - gs) < 1e-5 * grad_scale);
        }
    }
}

// --- (b) neighbours ----------------------------------------------------------------------------

TEST_CASE("SPH neighbours: agree with a naive check, symmetric, skip dead", "[reference][sph]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 0.4);
    const double h = 0.04;
    Particles p;
    for (int i = 0; i < 300; ++i) p.push({u(rng), u(rng)}, {0.0, 0.0}, i % 17 == 3 ? 0.0 : 1.0, 0);
    // An exact pair at r = h (0.5 and 1.0 are exact in binary): r <= h includes it.
    p.push({2.0, 2.0}, {0.0, 0.0}, 1.0, 0);
    p.push({2.5, 2.0}, {0.0, 0.0}, 1.0, 0);
    p.push({2.0, 2.5000001}, {0.0, 0.0}, 1.0, 0);

    const auto nb = neighbours(p, h);
    REQUIRE(nb.size() == p.size());
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < 300; ++i) {
        std::vector<int> naive;
        if (p.m[i] != 0.0)
            for (std::size_t j = 0; j < 300; ++j)
                if (j != i && p.m[j] != 0.0 && std::hypot(p.x[i].x - p.x[j].x, p.x[i].y - p.x[j].y) <= h)
                    naive.push_back(int(j));
        CHECK(nb[i] == naive);   // exact: same set, ascending
        for (int j : nb[i]) {
            CHECK(std::find(nb[std::size_t(j)].begin(), nb[std::size_t(j)].end(), int(i)) != nb[std::size_t(j)].end());
            ++pairs;
        }
    }
    CHECK(pairs > 300);   // the cloud is dense enough that this was not vacuous
    const auto nb2 = neighbours(p, 0.5);
    CHECK(nb2[300] == std::vector<int>{301});
    CHECK(nb2[301] == std::vector<int>{300});
    CHECK(nb2[302].empty());
}

// --- (c) momentum ------------------------------------------------------------------------------

namespace {

// A jittered lattice of two fluids with different rest densities, stiffnesses, viscosities and
// masses, random velocities, and a few dead slots scattered through it.
Particles mixed_cloud(const ParticleConfig& cfg, bool with_dead) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double h = double(cfg.h), s = 0.5 * h;
    Particles p;
    for (int b = 0; b < 16; ++b)
        for (int a = 0; a < 16; ++a) {
            const int f = (a + 2 * b) % 3 == 0 ? 1 : 0;
            const double m = lattice_mass(double(cfg.fluids[std::size_t(f)].rest_density), s, h) * (1.0 + 0.25 * u(rng));
            const glm::dvec2 x{5.0 + (a + 0.3 * u(rng)) * s, 5.0 + (b + 0.3 * u(rng)) * s};
            const glm::dvec2 v{u(rng), u(rng)};
            if (with_dead && (a * 16 + b) % 13 == 5) p.push(x + glm::dvec2{0.1 * s, 0.0}, v, 0.0, 1 - f);
            p.push(x, v, m, f);
        }
    return p;
}

}  // namespace

TEST_CASE("SPH forces: pressure and viscosity conserve momentum", "[reference][sph]") {
    // What is exactly true. The pair (i, j) adds to m_i a_i
    //     m_i/rho_i f_ij = -m_i m_j (p_i + p_j) / (2 rho_i rho_j) gradW(x_i - x_j)
    //                      + m_i m_j mu_ij (v_j - v_i) / (rho_i rho_j) lapW(r_ij),
    // a coefficient symmetric in i, j times something antisymmetric (gradW flips sign, v_j - v_i
    // flips sign), so sum_i m_i a_i = 0 up to round-off, whatever the densities. What is NOT
    // true: the force densities f_i themselves do not sum to zero (f_ij carries m_j/rho_j, f_ji
    // carries m_i/rho_i), so sum_i rho_i (a_i - g) != 0 once densities or masses differ; and
    // viscosity, acting along v_j - v_i rather than along x_i - x_j, does not conserve angular
    // momentum, while pressure (a central pair force) does.
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.gravity = {0.0f, 0.0f};
    cfg.fluids = {fluid("heavy", 1000.0, 300.0, 1.0), fluid("light", 600.0, 150.0, 3.0)};
    for (EquationOfState eos : {EquationOfState::Linear, EquationOfState::Clamped, EquationOfState::Tait}) {
        cfg.eos = eos;
        Particles p = mixed_cloud(cfg, true);
        density(cfg, p);
        forces(cfg, p);
        glm::dvec2 total{0.0}, total_f{0.0};
        double scale = 0.0, scale_f = 0.0;
        std::size_t live = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.m[i] == 0.0) continue;
            ++live;
            REQUIRE(finite(p.a[i]));
            total += p.m[i] * p.a[i];
            scale += p.m[i] * glm::length(p.a[i]);
            total_f += p.rho[i] * p.a[i];
            scale_f += p.rho[i] * glm::length(p.a[i]);
        }
        REQUIRE(live == 256);
        INFO("eos " << int(eos) << ": |sum m a| / sum |m a| = " << glm::length(total) / scale
                    << ", |sum f| / sum |f| = " << glm::length(total_f) / scale_f);
        // Round-off of ~256 * 20 terms of similar size: measured <= 5e-17 relative; 1e-12.
        CHECK(glm::length(total) < 1e-12 * scale);
        // The force densities do not balance: measured 1e-2 relative; asserting > 1e-6 shows
        // the momentum check above is not trivially satisfied by any symmetric-looking form.
        CHECK(glm::length(total_f) > 1e-6 * scale_f);
    }

    SECTION("pressure alone conserves angular momentum; viscosity does not") {
        // Torque about the centre of mass (any point, since sum m a = 0); scale =
        // sum m |x - x_c| |a|.
        auto torque = [](const Particles& q, double* scale) {
            glm::dvec2 c{0.0};
            double mass = 0.0;
            for (std::size_t i = 0; i < q.size(); ++i) {
                c += q.m[i] * q.x[i];
                mass += q.m[i];
            }
            c /= mass;
            double t = 0.0;
            *scale = 0.0;
            for (std::size_t i = 0; i < q.size(); ++i) {
                t += q.m[i] * cross(q.x[i] - c, q.a[i]);
                *scale += q.m[i] * glm::length(q.x[i] - c) * glm::length(q.a[i]);
            }
            return t;
        };
        cfg.eos = EquationOfState::Linear;
        cfg.fluids[0].viscosity = 0.0f;
        cfg.fluids[1].viscosity = 0.0f;
        Particles p = mixed_cloud(cfg, true);
        density(cfg, p);
        forces(cfg, p);
        double scale = 0.0;
        const double t_p = torque(p, &scale);
        INFO("pressure only: |torque| / scale = " << std::abs(t_p) / scale);
        CHECK(std::abs(t_p) < 1e-12 * scale);   // round-off only (measured ~1e-17)

        // Viscosity only (zero stiffness: p = 0): its pair forces are not central.
        cfg.fluids[0].viscosity = 1.0f;
        cfg.fluids[1].viscosity = 3.0f;
        cfg.fluids[0].stiffness = 0.0f;
        cfg.fluids[1].stiffness = 0.0f;
        Particles q = mixed_cloud(cfg, true);
        density(cfg, q);
        forces(cfg, q);
        double scale_v = 0.0;
        const double t_v = torque(q, &scale_v);
        INFO("viscosity only: |torque| / scale = " << std::abs(t_v) / scale_v);
        CHECK(std::abs(t_v) > 1e-6 * scale_v);   // far above round-off (measured 8.7e-4)
    }
}

TEST_CASE("SPH: dead particles contribute nothing and are not updated", "[reference][sph]") {
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.fluids = {fluid("heavy", 1000.0, 300.0, 1.0, 0.5, 0.0), fluid("light", 600.0, 150.0, 3.0, 0.2, 1.0)};
    cfg.interface_tension = 0.3f;
    cfg.eos = EquationOfState::Linear;
    Particles with = mixed_cloud(cfg, true), without = mixed_cloud(cfg, false);
    REQUIRE(with.size() > without.size());
    std::vector<glm::dvec2> dead_x;
    for (std::size_t i = 0; i < with.size(); ++i)
        if (with.m[i] == 0.0) dead_x.push_back(with.x[i]);
    step(cfg, {100.0, 100.0}, with, 1e-4);
    step(cfg, {100.0, 100.0}, without, 1e-4);
    // Live particles: bit-for-bit the same as without the dead slots (sums skip them, order kept).
    std::size_t k = 0, d = 0;
    for (std::size_t i = 0; i < with.size(); ++i) {
        if (with.m[i] == 0.0) {
            CHECK(with.x[i] == dead_x[d++]);   // not moved
            continue;
        }
        CHECK(with.rho[i] == without.rho[k]);
        CHECK(with.a[i] == without.a[k]);
        CHECK(with.x[i] == without.x[k]);
        ++k;
    }
    CHECK(k == without.size());
}

// --- (d) lattice rest state --------------------------------------------------------------------

TEST_CASE("SPH: a uniform lattice sits at rest density with zero pressure", "[reference][sph]") {
    ParticleConfig cfg;
    cfg.h = 0.04f;
    const double h = double(cfg.h), s = 0.5 * h, rho0 = 1000.0, k = 500.0;
    // The test's own lattice sum, over a lattice much bigger than the support.
    const Kernels W{h};
    double sum = 0.0;
    for (int b = -20; b <= 20; ++b)
        for (int a = -20; a <= 20; ++a) sum += W.poly6(std::hypot(a * s, b * s));
    const double m = rho0 / sum;
    CHECK(std::abs(lattice_mass(rho0, s, h) / m - 1.0) < 1e-14);   // same sum, other order

    const int N = 24;
    const glm::dvec2 v0{0.3, -0.1};
    for (EquationOfState eos : {EquationOfState::Linear, EquationOfState::Clamped, EquationOfState::Tait}) {
        cfg.eos = eos;
        // Surface and interface tension on, and a uniform velocity with viscosity: in the
        // interior none of them may act (|n| = 0 < 0.1/h, v_j - v_i = 0).
        cfg.fluids = {fluid("water", rho0, k, 2.0, 0.5, 1.0)};
        cfg.interface_tension = 0.7f;
        Particles p;
        for (int b = 0; b < N; ++b)
            for (int a = 0; a < N; ++a) p.push({0.3 + a * s, 0.2 + b * s}, v0, m, 0);
        density(cfg, p);
        forces(cfg, p);
        const glm::dvec2 g{double(cfg.gravity.x), double(cfg.gravity.y)};
        double worst_rho = 0.0, worst_p = 0.0, worst_a = 0.0, edge_a = 0.0;
        for (int b = 0; b < N; ++b)
            for (int a = 0; a < N; ++a) {
                const std::size_t i = std::size_t(b * N + a);
                const int margin = std::min(std::min(a, b), std::min(N - 1 - a, N - 1 - b));
                if (margin >= 2) {   // full support (h = 2 s) inside the block
                    worst_rho = std::max(worst_rho, std::abs(p.rho[i] / rho0 - 1.0));
                    worst_p = std::max(worst_p, std::abs(p.p[i]));
                }
                if (margin >= 4) worst_a = std::max(worst_a, glm::length(p.a[i] - g));   // neighbours too
                if (margin == 0) edge_a = std::max(edge_a, glm::length(p.a[i] - g));
            }
        INFO("eos " << int(eos) << ": rho err " << worst_rho << ", |p| " << worst_p << ", |a - g| " << worst_a
                    << ", edge |a - g| " << edge_a);
        CHECK(worst_rho < 1e-12);             // round-off of a ~13-term sum (measured 1.3e-15)
        CHECK(worst_p < 1e-12 * k * rho0);    // p ~ k rho0 * (rho/rho0 - 1), Tait 7x that
        CHECK(worst_a < 1e-8);                // m/s^2; round-off of cancelling pair forces
        CHECK(edge_a > 1.0);                  // the free edge does feel forces: not vacuous
    }
}

// --- (e) integrator and boundaries -------------------------------------------------------------

TEST_CASE("SPH obstacles: signed distances and gradients", "[reference][sph]") {
    Obstacle box;
    box.min = {0.4f, 0.4f};
    box.max = {0.6f, 0.6f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.25f, 0.75f};
    circle.radius = 0.125f;
    glm::dvec2 n;
    const double lo = double(0.4f), hi = double(0.6f);
    // Exact geometry up to float -> double of the scene values: 1e-12.
    CHECK(std::abs(obstacle_distance(box, {0.7, 0.7}, &n) - std::hypot(0.7 - hi, 0.7 - hi)) < 1e-12);
    CHECK(glm::length(n - glm::dvec2{std::sqrt(0.5), std::sqrt(0.5)}) < 1e-12);
    CHECK(std::abs(obstacle_distance(box, {0.45, 0.5}, &n) - (lo - 0.45)) < 1e-12);
    CHECK(n == glm::dvec2{-1.0, 0.0});
    CHECK(std::abs(obstacle_distance(box, {0.5, 0.1}, &n) - (lo - 0.1)) < 1e-12);
    CHECK(n == glm::dvec2{0.0, -1.0});
    CHECK(std::abs(obstacle_distance(circle, {0.25 + 0.3, 0.75 + 0.4}, &n) - 0.375) < 1e-12);
    CHECK(glm::length(n - glm::dvec2{0.6, 0.8}) < 1e-12);
    CHECK(std::abs(obstacle_distance(circle, {0.25, 0.7}, &n) - (0.05 - 0.125)) < 1e-12);
    CHECK(glm::length(n - glm::dvec2{0.0, -1.0}) < 1e-12);
    // Equally near two faces (the medial axis of a square box): the bottom/top face wins, as
    // in kernels/geometry.glsl and engine/geometry/distance.cpp.
    const double mid = 0.5 * (lo + hi);   // the box's centre in double
    CHECK(std::abs(obstacle_distance(box, {mid, mid}, &n) - (lo - mid)) < 1e-12);
    CHECK(n == glm::dvec2{0.0, 1.0});
    CHECK(std::abs(obstacle_distance(box, {0.45, 0.45}, &n) - (lo - 0.45)) < 1e-12);
    CHECK(n == glm::dvec2{0.0, -1.0});

    // The gradient is the unit gradient of the distance (central differences, away from the
    // medial axis and corners where d is not differentiable): 1e-6.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int t = 0; t < 400; ++t) {
        const glm::dvec2 x{u(rng), u(rng)};
        const glm::dvec2 rel = glm::abs(x - glm::dvec2{0.5, 0.5});
        if (std::abs(rel.x - rel.y) < 0.01 || std::abs(rel.x - 0.1) < 0.01 || std::abs(rel.y - 0.1) < 0.01) continue;
        if (glm::length(x - glm::dvec2{0.25, 0.75}) < 0.01) continue;
        for (const Obstacle* o : {&box, &circle}) {
            const double e = 1e-6;
            obstacle_distance(*o, x, &n);
            const glm::dvec2 fd{(obstacle_distance(*o, x + glm::dvec2{e, 0}, nullptr) - obstacle_distance(*o, x - glm::dvec2{e, 0}, nullptr)) / (2 * e),
                                (obstacle_distance(*o, x + glm::dvec2{0, e}, nullptr) - obstacle_distance(*o, x - glm::dvec2{0, e}, nullptr)) / (2 * e)};
            CHECK(glm::length(n - fd) < 1e-6);
            CHECK(std::abs(glm::length(n) - 1.0) < 1e-12);
        }
        ++checked;
    }
    CHECK(checked > 300);
}

TEST_CASE("SPH integrate: free fall, then the floor holds the particle at b", "[reference][sph]") {
    ParticleConfig cfg = one_fluid_config();
    const double b = skin(cfg), g = -double(cfg.gravity.y), dt = 1e-3, y0 = 0.3;
    const glm::dvec2 domain{1.0, 1.0};
    Particles p;
    p.push({0.5, y0}, {0.0, 0.0}, 0.4, 0);
    bool touched = false;
    for (int n = 1; n <= 1000; ++n) {
        step(cfg, domain, p, dt);
        // A lone particle feels only gravity; semi-implicit Euler gives exactly
        // v_n = -n g dt, y_n = y0 - g dt^2 n (n + 1) / 2 until contact (1e-12: round-off).
        const double y_free = y0 - g * dt * dt * n * (n + 1) / 2.0;
        if (!touched && y_free >= b) {
            CHECK(std::abs(p.x[0].y - y_free) < 1e-12);
            CHECK(std::abs(p.v[0].y + n * g * dt) < 1e-12);
        } else {
            touched = true;
        }
        REQUIRE(p.x[0].y >= b);   // exact: the wall sets y = b
        CHECK(p.x[0].x == 0.5);   // no sideways motion at all
    }
    CHECK(touched);
    // After 1 s (contact at ~0.25 s, restitution 0.1) it rests on the skin: within one step's
    // fall of b and with at most one step's worth of speed.
    CHECK(p.x[0].y - b < g * dt * dt * 2.0);
    CHECK(std::abs(p.v[0].y) <= g * dt * (1.0 + 1e-12));
}

TEST_CASE("SPH integrate: particles thrown at obstacles end outside them", "[reference][sph]") {
    ParticleConfig cfg = one_fluid_config();
    cfg.gravity = {0.0f, -2.0f};
    const double b = skin(cfg), dt = 1e-3;
    const glm::dvec2 domain{1.0, 1.0};
    Obstacle box;
    box.min = {0.4f, 0.4f};
    box.max = {0.6f, 0.6f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.5f, 0.5f};
    circle.radius = 0.1f;
    for (const Obstacle& o : {box, circle}) {
        cfg.obstacles = {o};
        // Slow throws hit the surface; the 200 m/s ones jump 0.2 per step, deep inside.
        for (double speed : {1.0, 5.0, 200.0})
            for (double angle : {0.0, 0.3, -0.6, 1.2}) {
                Particles p;
                const glm::dvec2 dir{std::cos(angle), std::sin(angle)};
                p.push(glm::dvec2{0.5, 0.5} - 0.3 * dir, speed * dir, 0.4, 0);
                double worst = std::numeric_limits<double>::infinity();
                for (int n = 0; n < 300; ++n) {
                    step(cfg, domain, p, dt);
                    worst = std::min(worst, obstacle_distance(o, p.x[0], nullptr));
                }
                INFO("shape " << int(o.shape) << " speed " << speed << " angle " << angle);
                // After every step d >= b up to the round-off of x + (b - d) n (1e-12 m).
                CHECK(worst >= b - 1e-12);
                CHECK(p.x[0].x >= b);
                CHECK(p.x[0].y >= b);
                CHECK(p.x[0].x <= 1.0 - b);
                CHECK(p.x[0].y <= 1.0 - b);
            }
    }
}

TEST_CASE("SPH integrate: restitution and friction of the contact response", "[reference][sph]") {
    ParticleConfig cfg = one_fluid_config();
    cfg.gravity = {0.0f, 0.0f};
    const double b = skin(cfg), dt = 1e-3;
    const glm::dvec2 domain{1.0, 1.0};

    SECTION("restitution 0 kills the normal velocity at the floor") {
        cfg.restitution = 0.0f;
        cfg.friction = 0.25f;
        Particles p;
        p.push({0.5, b + 0.001}, {1.0, -2.0}, 0.4, 0);
        step(cfg, domain, p, dt);
        CHECK(p.x[0].y == b);        // exact
        CHECK(p.v[0].y == 0.0);      // exact: 0 * v_n
        CHECK(p.v[0].x == 0.75);     // exact: (1 - 0.25) * v_t
    }
    SECTION("restitution 0 at a circle leaves only tangential velocity") {
        cfg.restitution = 0.0f;
        cfg.friction = 0.0f;
        Obstacle c;
        c.shape = Obstacle::Shape::Circle;
        c.center = {0.5f, 0.5f};
        c.radius = 0.1f;
        cfg.obstacles = {c};
        Particles p;
        p.push({0.5 + 0.06, 0.5 + 0.08}, {-1.0, 0.3}, 0.4, 0);   // inside, n = (0.6, 0.8)
        step(cfg, domain, p, dt);
        glm::dvec2 n;
        const double d = obstacle_distance(c, p.x[0], &n);
        CHECK(std::abs(d - b) < 1e-12);                  // on the skin, round-off
        CHECK(std::abs(glm::dot(p.v[0], n)) < 1e-12);    // normal part gone
    }
    SECTION("restitution 1, friction 0 reflects the normal velocity and keeps the speed") {
        cfg.restitution = 1.0f;
        cfg.friction = 0.0f;
        Particles p;
        p.push({1.0 - b - 0.0005, 0.5}, {3.0, 1.0}, 0.4, 0);
        step(cfg, domain, p, dt);
        CHECK(p.x[0].x == 1.0 - b);
        CHECK(p.v[0] == glm::dvec2{-3.0, 1.0});   // exact
    }
    SECTION("a particle in the skin that is already leaving keeps its velocity") {
        cfg.restitution = 0.0f;
        cfg.friction = 1.0f;
        Particles p;
        p.push({0.5, 0.001}, {0.5, 0.2}, 0.4, 0);   // inside the skin, moving up
        step(cfg, domain, p, dt);
        CHECK(p.x[0].y == b);
        CHECK(p.v[0] == glm::dvec2{0.5, 0.2});
    }
    SECTION("obstacles are applied before the walls: the domain wins") {
        Obstacle box;   // reaches into the floor skin; its nearest face pushes the particle down
        box.min = {0.2f, 0.001f};
        box.max = {0.8f, 0.5f};
        cfg.obstacles = {box};
        Particles p;
        p.push({0.5, 0.002}, {0.0, 0.0}, 0.4, 0);
        step(cfg, domain, p, dt);
        CHECK(p.x[0].y == b);   // pushed to 0.001 - b < 0 by the box, then exactly b by the floor
    }
    SECTION("kill zones set m = 0, and a dead particle is frozen") {
        KillZone k;
        k.min = {0.6f, 0.0f};
        k.max = {1.0f, 1.0f};
        cfg.kill_zones = {k};
        Particles p;
        p.push({0.55, 0.5}, {20.0, 0.0}, 0.4, 0);   // 0.02 per step: in the zone after 3 steps
        p.push({0.3, 0.5}, {0.0, 0.0}, 0.4, 0);
        for (int n = 0; n < 3; ++n) step(cfg, domain, p, dt);
        REQUIRE(p.m[0] == 0.0);
        const glm::dvec2 frozen = p.x[0];
        for (int n = 0; n < 5; ++n) step(cfg, domain, p, dt);
        CHECK(p.x[0] == frozen);
        CHECK(p.m[1] == 0.4);
        CHECK(momentum(p) == glm::dvec2{0.0, 0.0});
    }
}

// --- (f) a small dam break ---------------------------------------------------------------------

namespace {

struct DamStats {
    double e0 = 0.0, worst_rise = 0.0, final_e = 0.0, final_ke = 0.0, front = 0.0, t = 0.0, dt_min = 1.0;
};

// A 10 x 20 block (200 particles, spacing h/2, 0.2 m x 0.4 m) in the corner of a 0.8 m x
// 0.5 m box, stepped with the adaptive dt of the spec computed from the current state
// (density -> forces -> dt -> integrate). Every step checks: finite, and inside [b, L - b]
// (exact: walls are applied last and set the coordinate to b or L - b).
DamStats run_dam(const ParticleConfig& cfg, int steps, int second_fluid_every = 0) {
    const double h = double(cfg.h), s = 0.5 * h, b = skin(cfg);
    const glm::dvec2 domain{0.8, 0.5};
    const glm::dvec2 g{double(cfg.gravity.x), double(cfg.gravity.y)};
    Particles p;
    for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 10; ++i) {
            const int f = second_fluid_every > 0 && (j / second_fluid_every) % 2 == 1 ? 1 : 0;
            const double m = lattice_mass(double(cfg.fluids[std::size_t(f)].rest_density), s, h);
            p.push({(i + 0.5) * s, (j + 0.5) * s}, {0.0, 0.0}, m, f);
        }
    auto energy = [&] { return kinetic_energy(p) + potential_energy(p, g); };
    DamStats st;
    st.e0 = energy();
    st.worst_rise = -std::numeric_limits<double>::infinity();
    for (int n = 0; n < steps; ++n) {
        density(cfg, p);
        forces(cfg, p);
        const double dt = adaptive_dt(cfg, p);
        REQUIRE(dt > 0.0);
        REQUIRE(std::isfinite(dt));
        st.dt_min = std::min(st.dt_min, dt);
        integrate(cfg, domain, p, dt);
        st.t += dt;
        st.worst_rise = std::max(st.worst_rise, energy() - st.e0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            REQUIRE(finite(p.x[i]));
            REQUIRE(finite(p.v[i]));
            REQUIRE(p.x[i].x >= b);
            REQUIRE(p.x[i].y >= b);
            REQUIRE(p.x[i].x <= domain.x - b);
            REQUIRE(p.x[i].y <= domain.y - b);
        }
    }
    st.final_e = energy();
    st.final_ke = kinetic_energy(p);
    for (auto& x : p.x) st.front = std::max(st.front, x.x);
    return st;
}

}  // namespace

TEST_CASE("SPH dam break: inside, finite, and mechanical energy does not grow", "[reference][sph]") {
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.eos = EquationOfState::Clamped;
    // c = sqrt(k) = 31.6 m/s, ten times the ~3 m/s a 0.4 m column reaches.
    cfg.fluids = {fluid("water", 1000.0, 1000.0, 1.0)};
    const double s = 0.5 * double(cfg.h);
    const DamStats st = run_dam(cfg, 200);
    const double pe0 = st.e0;   // at rest; the floor is y = 0, so this is m g (height) > 0
    INFO("t = " << st.t << " s, dt_min = " << st.dt_min << ", worst energy rise / PE0 = " << st.worst_rise / pe0
                << ", final (E - E0) / PE0 = " << (st.final_e - st.e0) / pe0 << ", front " << st.front);
    // Viscosity, wall friction/restitution and compression only take mechanical energy away;
    // semi-implicit Euler itself loses 1/2 m g^2 dt^2 per step in free fall. Allowed rise:
    // 1e-3 of the initial potential energy (measured: it never rises above E0 at all).
    CHECK(st.worst_rise <= 1e-3 * pe0);
    CHECK(st.final_e < st.e0);               // it did dissipate
    CHECK(st.final_ke > 1e-3 * pe0);         // and it did move (the column is collapsing)
    CHECK(st.front > 10 * s);                // the front left the initial block
}

TEST_CASE("SPH dam break, long and with two fluids: bounded energy", "[reference][sph][slow]") {
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.eos = EquationOfState::Clamped;
    cfg.fluids = {fluid("water", 1000.0, 1000.0, 1.0)};
    const double s = 0.5 * double(cfg.h);

    SECTION("one fluid, 3000 steps: through the collapse and the run-up on the far wall") {
        const DamStats st = run_dam(cfg, 3000);
        INFO("t = " << st.t << " s, dt_min = " << st.dt_min << ", worst energy rise / PE0 = " << st.worst_rise / st.e0
                    << ", final (E - E0) / PE0 = " << (st.final_e - st.e0) / st.e0 << ", front " << st.front);
        CHECK(st.worst_rise <= 1e-3 * st.e0);   // as above
        CHECK(st.front > 30 * s);               // it reached far along the floor
    }
    SECTION("two fluids, surface and interface tension: stays finite and inside") {
        // Same rest density (see the next section for why), different stiffness, viscosity,
        // surface tension and interface colour, in alternating 4-row layers.
        cfg.fluids = {fluid("a", 1000.0, 1000.0, 1.0, 0.5, 0.0), fluid("b", 1000.0, 800.0, 2.0, 0.3, 1.0)};
        cfg.interface_tension = 0.5f;
        const DamStats st = run_dam(cfg, 3000, 4);
        INFO("t = " << st.t << " s, worst energy rise / PE0 = " << st.worst_rise / st.e0
                    << ", final (E - E0) / PE0 = " << (st.final_e - st.e0) / st.e0);
        // Colour-field tension is not derived from an energy: it can release "surface energy"
        // of the block's sharp corners into motion (here measured: no rise, -6e-6 PE0; one
        // fluid with sigma = 0.5 everywhere rises by 6.8e-2 PE0 in a side run). 0.1 PE0 is the
        // stated bound: a blow-up would be orders of magnitude above it.
        CHECK(st.worst_rise <= 0.1 * st.e0);
    }
    SECTION("Tait, and two rest densities: stays finite and inside") {
        // No energy bound here, on purpose. With a law that has negative pressures (Tait,
        // linear), the block's free surface starts below rest density, i.e. with stored
        // elastic energy k (ln(rho/rho0) + rho0/rho - 1) per kg, which is 20-70x the potential
        // energy at k = 1000; with two rest densities, the summed density of a light particle
        // next to heavy ones is above its rho0 (the density-ratio artefact of Müller 2005 SPH).
        // Both turn into kinetic energy. Only finiteness and the domain (in run_dam) are checked.
        cfg.eos = EquationOfState::Tait;
        cfg.fluids = {fluid("heavy", 1000.0, 1000.0, 1.0, 0.5, 0.0), fluid("light", 700.0, 800.0, 2.0, 0.3, 1.0)};
        cfg.interface_tension = 0.5f;
        const DamStats st = run_dam(cfg, 3000, 4);
        INFO("t = " << st.t << " s, worst energy rise / PE0 = " << st.worst_rise / st.e0);
        CHECK(std::isfinite(st.final_e));
    }
}
