// The weakly compressible solver's passes (particles.solver "wcsph", docs/kernels.md "Weakly
// compressible SPH") on the GPU against an independent double-precision CPU reference written
// here (brute-force neighbours, its own cubic spline), particle by particle: the density with
// boundary particles in each of the three density sums (rest volume, number density after
// Solenthaler & Pajarola 2008, mass density), Tait's pressure, the symmetric pressure force
// of each sum, Monaghan's artificial viscosity, Morris's physical viscosity and the
// symplectic Euler step with Coulomb wall friction.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>

#include "sph/particle_fluid.hpp"
#include "support/gpu_fixture.hpp"

using namespace slosh;

namespace {

const glm::vec2 kDomain{0.8f, 0.5f};

// Cubic spline in 2D, support h (Monaghan 1992): W = s (6 (q^3 - q^2) + 1), q <= 1/2;
// 2 s (1 - q)^3, q <= 1; s = 40 / (7 pi h^2).
struct Cubic {
    double h, s;
    explicit Cubic(double h_) : h(h_), s(40.0 / (7.0 * std::numbers::pi * h_ * h_)) {}
    double W(double r) const {
        const double q = r / h;
        if (q >= 1) return 0;
        return q <= 0.5 ? s * (6 * (q * q * q - q * q) + 1) : 2 * s * (1 - q) * (1 - q) * (1 - q);
    }
    double dW(double r) const {
        const double q = r / h;
        if (q >= 1) return 0;
        return q <= 0.5 ? s / h * (18 * q * q - 12 * q) : -6 * s / h * (1 - q) * (1 - q);
    }
    glm::dvec2 grad(glm::dvec2 d) const {
        const double r = glm::length(d);
        return r > 0 ? dW(r) / r * d : glm::dvec2(0);
    }
};

ParticleConfig wcsph_config(bool viscous) {
    ParticleConfig c;
    c.solver = ParticleSolver::Wcsph;
    c.domain = kDomain;
    c.h = 0.04f;
    c.capacity = 1024;
    c.friction = 0.0f;
    c.artificial_viscosity = 0.05f;
    c.sound_speed = 20.0f;   // no blocks to set it from here
    FluidType water, heavy;
    water.name = "water";
    water.viscosity = 0.0f;
    heavy.name = "heavy";
    heavy.rest_density = 2500.0f;
    heavy.viscosity = viscous ? 3.0f : 0.0f;
    c.fluids = {water, heavy};
    Obstacle box;
    box.min = {0.5f, 0.05f};
    box.max = {0.6f, 0.2f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.25f, 0.3f};
    circle.radius = 0.06f;
    c.obstacles = {box, circle};
    return c;
}

// A jittered lattice at the spacing with random velocities, compressed by up to 4 % so the
// Tait pressure is far from 0, two fluids, near the walls and the obstacles.
std::vector<sph::NewParticle> particles(const ParticleConfig& c, std::mt19937& rng) {
    std::uniform_real_distribution<double> jitter(-0.002, 0.002), vel(-0.5, 0.5), u(0, 1);
    std::vector<sph::NewParticle> out;
    const double s = 0.96 * c.lattice();
    for (double y = 0.012; y < 0.45; y += s)
        for (double x = 0.012; x < 0.78; x += s) {
            glm::dvec2 p{x + jitter(rng), y + jitter(rng)};
            bool inside = false;
            for (const Obstacle& o : c.obstacles) {
                if (o.shape == Obstacle::Shape::Box)
                    inside |= p.x > o.min.x - 0.01 && p.x < o.max.x + 0.01 && p.y > o.min.y - 0.01 && p.y < o.max.y + 0.01;
                else
                    inside |= glm::length(p - glm::dvec2(o.center)) < o.radius + 0.01;
            }
            if (inside) continue;
            const int fluid = u(rng) < 0.3 ? 1 : 0;
            const double m = double(c.fluids[std::size_t(fluid)].rest_density) * c.lattice() * c.lattice() * (0.9 + 0.2 * u(rng));
            out.push_back({p, {vel(rng), vel(rng)}, m, fluid});
        }
    return out;
}

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "wcsph density, pressure, forces and step match the double reference",
                 "[kernels][sph][wcsph]") {
    const bool viscous = GENERATE(false, true);
    const float mu_f = GENERATE(0.0f, 0.4f);   // free slip; Coulomb friction at the walls
    const DensitySum sum = GENERATE(DensitySum::RestVolume, DensitySum::NumberDensity, DensitySum::MassDensity);
    std::mt19937 rng(viscous ? 7 : 5);
    ParticleConfig cfg = wcsph_config(viscous);
    cfg.friction = mu_f;
    cfg.density_sum = sum;
    sph::ParticleFluid fluid(*ctx, cfg, kDomain, {});
    const std::vector<sph::NewParticle> in = particles(cfg, rng);
    fluid.import_now(fluid.allocate(in, 0));
    const float dt = 2e-4f;
    run([&](gpu::Recorder& rec) {
        fluid.record_bin(rec);
        fluid.record_find_neighbours(rec);
        fluid.record_wcsph_density(rec);
        fluid.record_wcsph_forces(rec, dt);
    });
    const sph::ParticleData d = fluid.download_solver();
    run([&](gpu::Recorder& rec) { fluid.record_advect(rec, dt); });   // wcsph: the integration
    const sph::ParticleData after = fluid.download();
    CHECK(first_bad_tag() == gpu::kNoTag);

    // The reference, in double, from the same inputs (the imported particles and the
    // engine's boundary particles, which are input preparation shared with every solver).
    const sph::BoundaryParticles& B = fluid.boundary();
    REQUIRE(B.size() > 100);
    const std::size_t n = d.m.size();
    REQUIRE(n == in.size());
    const Cubic K(cfg.h);
    const double c0 = fluid.sound_speed(), alpha = cfg.artificial_viscosity, hs = 0.5 * cfg.h;
    REQUIRE(c0 > 1.0);
    std::vector<double> rho0(n), V(n), theta(n), p(n), kappa(n);
    for (std::size_t i = 0; i < n; ++i) {
        rho0[i] = cfg.fluids[std::size_t(in[i].fluid)].rest_density;
        V[i] = in[i].m / rho0[i];
    }
    // theta_i = rho_i / rho0_i: rest volume sum_j V_j W_ij; number density V_i sum_j W_ij
    // (rho_i = m_i delta_i); mass density sum_j m_j W_ij / rho0_i; j includes i. Then the
    // boundary particles' volumes in every sum (Akinci 2012).
    for (std::size_t i = 0; i < n; ++i) {
        double t = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const double w = K.W(glm::length(in[i].x - in[j].x));
            t += (sum == DensitySum::RestVolume ? V[j] : sum == DensitySum::NumberDensity ? V[i] : in[j].m / rho0[i]) * w;
        }
        for (std::size_t b = 0; b < B.size(); ++b) t += double(B.V[b]) * K.W(glm::length(in[i].x - glm::dvec2(B.x[b])));
        theta[i] = t;
        p[i] = std::max(rho0[i] * c0 * c0 / 7.0 * (std::pow(t, 7) - 1.0), 0.0);
        kappa[i] = p[i] / (t * t);
    }
    double worst_theta = 0, worst_p = 0, worst_a = 0, worst_x = 0, worst_v = 0, a_scale = 0, p_max = 0, theta_max = 0;
    std::vector<glm::dvec2> acc(n), wall(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double rho_i = rho0[i] * theta[i];
        const double mu_i = cfg.fluids[std::size_t(in[i].fluid)].viscosity;
        glm::dvec2 a(cfg.gravity);
        for (std::size_t j = 0; j < n; ++j) {
            const glm::dvec2 dx = in[i].x - in[j].x;
            const double r = glm::length(dx);
            if (j == i || r >= cfg.h || r == 0) continue;
            const glm::dvec2 g = K.grad(dx);
            // The symmetric pressure force of each sum, from its own definitions: rest volume
            // m_i a_i = -sum_j V_i V_j (kappa_i + kappa_j) grad W; number density (S&P 2008
            // with volumes 1 / delta = V theta^-1) m_i a_i = -sum_j (p_i / delta_i^2 + p_j /
            // delta_j^2) grad W; mass density a_i = -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad W.
            const double delta_i = theta[i] / V[i], delta_j = theta[j] / V[j];
            if (sum == DensitySum::RestVolume)
                a -= V[i] * V[j] * (kappa[i] + kappa[j]) / in[i].m * g;
            else if (sum == DensitySum::NumberDensity)
                a -= (p[i] / (delta_i * delta_i) + p[j] / (delta_j * delta_j)) / in[i].m * g;
            else
                a -= in[j].m * (p[i] / std::pow(rho0[i] * theta[i], 2) + p[j] / std::pow(rho0[j] * theta[j], 2)) * g;
            const glm::dvec2 vij = in[i].v - in[j].v;
            const double vx = glm::dot(vij, dx), rho_j = rho0[j] * theta[j];
            if (vx < 0) {
                const double mu = hs * vx / (r * r + 0.01 * hs * hs);
                a -= in[j].m * (-alpha * c0 * mu / (0.5 * (rho_i + rho_j))) * g;
            }
            const double mu_j = cfg.fluids[std::size_t(in[j].fluid)].viscosity;
            if (mu_i + mu_j > 0)
                a += in[j].m * (mu_i + mu_j) / (rho_i * rho_j) * glm::dot(dx, g) / (r * r + 0.01 * cfg.h * cfg.h) * vij;
        }
        glm::dvec2 aw(0);
        if (kappa[i] != 0)
            for (std::size_t b = 0; b < B.size(); ++b)
                aw -= kappa[i] * double(B.V[b]) / rho0[i] * K.grad(in[i].x - glm::dvec2(B.x[b]));
        acc[i] = a + aw;
        wall[i] = aw;
        a_scale = std::max(a_scale, glm::length(a));
        p_max = std::max(p_max, p[i]);
    }
    int compressed = 0, slowed = 0;
    for (std::size_t i = 0; i < n; ++i) {
        compressed += p[i] > 0;
        worst_theta = std::max(worst_theta, std::abs(double(d.theta[i]) - theta[i]) / theta[i]);
        theta_max = std::max(theta_max, theta[i]);
        worst_p = std::max(worst_p, std::abs(double(d.p[i]) - p[i]) / p_max);
        worst_a = std::max(worst_a, glm::length(glm::dvec2(d.a[i]) - acc[i]) / a_scale);
        // The step: v += dt a; Coulomb: the tangential velocity (to the wall's normal impulse
        // dv_n = dt a_wall, still walls) loses at most mu_f |dv_n|; x += dt v. (No particle
        // reaches the SDF clamp's skin in one step here.)
        glm::dvec2 v1 = in[i].v + double(dt) * acc[i];
        const glm::dvec2 dvn = double(dt) * wall[i];
        if (mu_f > 0 && glm::length(dvn) > 0) {
            const glm::dvec2 nrm = dvn / glm::length(dvn), ut = v1 - glm::dot(v1, nrm) * nrm;
            const double lt = glm::length(ut);
            if (lt > 0) v1 -= ut * (std::min(lt, double(mu_f) * glm::length(dvn)) / lt);
            slowed += std::min(lt, double(mu_f) * glm::length(dvn)) > 1e-4;
        }
        const glm::dvec2 x1 = in[i].x + double(dt) * v1;
        worst_v = std::max(worst_v, glm::length(glm::dvec2(after.v[i]) - v1));
        worst_x = std::max(worst_x, glm::length(glm::dvec2(after.x[i]) - x1));
    }
    INFO("density sum " << density_sum_name(sum));
    INFO(n << " particles, " << B.size() << " boundary particles, " << compressed << " compressed, c0 " << c0
            << " m/s, mu_f " << mu_f << ", " << slowed << " slowed by friction, max p " << p_max << " Pa, max |a| " << a_scale << " m/s^2");
    INFO("max theta " << theta_max << ", worst: theta " << worst_theta << " relative, p " << worst_p << " of max p, a " << worst_a << " of max |a|, v " << worst_v
                         << " m/s, x " << worst_x << " m");
    CHECK(compressed > int(n) / 2);   // the pressure term is exercised
    if (mu_f > 0) CHECK(slowed > 20);   // friction changes the step of the wall rows by > 1e-4 m/s
    // theta: a sum of ~12 float terms from float inputs (positions, masses) the reference
    // holds in double, near 1 (up to 2.1 in the mass density, where a water particle sums its
    // heavy neighbours' masses): measured 1.6e-6 relative (rest volume, number density), 2.3e-6
    // (mass density). p = B (theta^7 - 1) amplifies theta's rounding 7x; the force sums ~20
    // terms of size p/rho h against their total.
    CHECK(worst_theta < 3e-6);
    CHECK(worst_p < 1e-4);
    CHECK(worst_a < 1e-4);
    // One step of 2e-4 s: |dv| = dt |a| error ~1e-4 dt max|a|, plus float rounding of v and x.
    CHECK(worst_v < 1e-4 * double(dt) * a_scale + 1e-6);
    CHECK(worst_x < 1e-6);
}

// One fluid of one rest volume (as blocks and hoses make it): the number density of
// Solenthaler & Pajarola is the rest-volume sum written another way (V0 sum_j W_ij = sum_j V0
// W_ij; V0^2 (kappa_i + kappa_j) / m = V0 (kappa_i + kappa_j) / rho0), so the two differ only
// in float rounding: theta within 2e-6 (a few ulps of ~1), the acceleration within 1e-5 of
// the largest. The mass density of uniform masses is the same sum again.
TEST_CASE_METHOD(test::GpuFixture, "wcsph's density sums agree for one fluid of uniform mass",
                 "[kernels][sph][wcsph]") {
    std::mt19937 rng(11);
    ParticleConfig cfg = wcsph_config(false);
    cfg.fluids.resize(1);
    std::vector<sph::NewParticle> in = particles(cfg, rng);
    const double m = double(cfg.fluids[0].rest_density) * cfg.lattice() * cfg.lattice();
    for (sph::NewParticle& q : in) {
        q.fluid = 0;
        q.m = m;
    }
    auto run_with = [&](DensitySum sum) {
        ParticleConfig c = cfg;
        c.density_sum = sum;
        sph::ParticleFluid fluid(*ctx, c, kDomain, {});
        fluid.import_now(fluid.allocate(in, 0));
        run([&](gpu::Recorder& rec) {
            fluid.record_bin(rec);
            fluid.record_find_neighbours(rec);
            fluid.record_wcsph_density(rec);
            fluid.record_wcsph_forces(rec, 2e-4f);
        });
        CHECK(first_bad_tag() == gpu::kNoTag);
        return fluid.download_solver();
    };
    const sph::ParticleData base = run_with(DensitySum::RestVolume);
    for (DensitySum sum : {DensitySum::NumberDensity, DensitySum::MassDensity}) {
        const sph::ParticleData d = run_with(sum);
        REQUIRE(d.theta.size() == base.theta.size());
        double worst_theta = 0, worst_a = 0, a_scale = 0;
        for (std::size_t i = 0; i < d.theta.size(); ++i) {
            worst_theta = std::max(worst_theta, std::abs(double(d.theta[i]) - double(base.theta[i])));
            worst_a = std::max(worst_a, double(glm::length(d.a[i] - base.a[i])));
            a_scale = std::max(a_scale, double(glm::length(base.a[i])));
        }
        INFO(density_sum_name(sum) << " against rest_volume, " << d.theta.size() << " particles: theta " << worst_theta
                                   << ", a " << worst_a / a_scale << " of max |a| " << a_scale);
        CHECK(worst_theta < 2e-6);
        CHECK(worst_a < 1e-5 * a_scale);
    }
}

// c0 = 10 sqrt(v_src^2 + 2 g H): H the highest initial fluid, or with none (a scene the game
// fills) the domain's height, so the Tait stiffness is never degenerate.
TEST_CASE_METHOD(test::GpuFixture, "wcsph's speed of sound comes from the fill height, else the domain's",
                 "[kernels][sph][wcsph]") {
    ParticleConfig c = wcsph_config(false);
    c.sound_speed = 0.0f;
    c.obstacles.clear();
    {
        sph::ParticleFluid empty(*ctx, c, kDomain, {});
        CHECK(empty.sound_speed() == Approx(10.0 * std::sqrt(2.0 * 9.81 * 0.5)).epsilon(1e-5));
    }
    c.blocks = {{{0.0f, 0.0f}, {0.2f, 0.2f}, 0, {0, 0}}};
    sph::ParticleFluid pool(*ctx, c, kDomain, {});
    CHECK(pool.sound_speed() == Approx(10.0 * std::sqrt(2.0 * 9.81 * 0.2)).epsilon(1e-5));
}
