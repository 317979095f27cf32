// Position-based fluids (particles.solver "pbf", docs/kernels.md "PBF") on the GPU against the
// independent double-precision CPU reference (reference/sph_reference.cpp pbf_substep:
// brute-force neighbours, its own kernels), particle by particle over whole substeps: the
// prediction, lambda and the Jacobi position corrections of the fixed iterations against the
// boundary particles, the tensile term, Morris's viscosity, v = (x* - x) / dt, Coulomb wall
// friction, XSPH and the solid clamp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "reference/sph_reference.hpp"
#include "sph/kernels.hpp"
#include "sph/particle_fluid.hpp"
#include "support/gpu_fixture.hpp"
#include "support/sph.hpp"

using namespace slosh;
namespace ref = slosh::reference::sph;

namespace {

const glm::vec2 kDomain{0.8f, 0.5f};

ParticleConfig pbf_config(bool viscous, float mu_f, float tensile) {
    ParticleConfig c;
    c.solver = ParticleSolver::Pbf;
    c.domain = kDomain;
    c.h = 0.04f;
    c.capacity = 1024;
    c.friction = mu_f;
    c.iterations = 4;
    c.xsph = 0.01f;
    c.tensile = tensile;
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
    circle.center = {0.25f, 0.2f};
    circle.radius = 0.06f;
    c.obstacles = {box, circle};
    return c;
}

// A jittered lattice compressed by 4 % (the constraints have work), random velocities, two
// fluids with masses spread +-10 %, against the walls and around the obstacles: about 600 particles.
std::vector<sph::NewParticle> particles(const ParticleConfig& c, std::mt19937& rng) {
    return test::jittered_two_fluid_lattice(c, rng, {0.78, 0.3});
}

struct Variant {
    bool viscous;
    float mu_f, tensile;
};

}  // namespace

// Three substeps of 1/120 s (a 1/60 s frame in two, the step PBF is for). Float against double:
// theta is a sum of ~15 terms near 1 (a few ulps); lambda = -C / (D + eps) turns theta's rounding
// into relative errors of ~1e-5 of max |lambda| where C is small; the corrections move x by
// ~w lambda V0 |grad W| and v = dx / dt magnifies position rounding (~1e-8 m) by 1 / dt.
// Measured (llvmpipe, 2026-12-16) over the three variants and three substeps: x <= 3.2e-7 m,
// v <= 2.3e-5 m/s, theta <= 9.9e-6, sum lambda <= 9.1e-6 of its max; the bounds are 4-5x that.
// The reference without friction and s_corr differs by > 1e-3 m/s for many particles where
// either is on: both terms are exercised.
TEST_CASE_METHOD(test::GpuFixture, "pbf substeps match the double reference particle by particle",
                 "[kernels][sph][pbf]") {
    const Variant var = GENERATE(Variant{false, 0.0f, 0.0f}, Variant{true, 0.4f, 0.0f}, Variant{false, 0.0f, 0.1f});
    std::mt19937 rng(var.viscous ? 11 : 3);
    const ParticleConfig cfg = pbf_config(var.viscous, var.mu_f, var.tensile);
    sph::ParticleFluid fluid(*ctx, cfg, kDomain, {});
    const std::vector<sph::NewParticle> in = particles(cfg, rng);
    fluid.import_now(fluid.allocate(in, 0));

    ref::Particles P = test::to_reference(in);
    const sph::BoundaryParticles& BP = fluid.boundary();
    REQUIRE(BP.size() > 100);
    const ref::Boundary B = test::to_reference(BP);
    ref::PbfParams params;
    params.iterations = cfg.iterations;
    params.d_lat = sph::pbf_lattice_denominator(cfg);
    params.eps = double(cfg.relaxation) * params.d_lat;
    params.tensile = cfg.tensile;
    params.dq = sph::kPbfTensileDq;
    params.xsph = cfg.xsph;
    params.friction = var.mu_f;
    ref::PbfState S = ref::pbf_start(cfg, P);
    // The same reference without wall friction and without the tensile term: shows each acts.
    ref::Particles P_plain = P;
    ref::PbfState S_plain = S;
    ref::PbfParams plain = params;
    plain.friction = 0.0;
    plain.tensile = 0.0;

    const std::size_t n = in.size();
    const double dt = 1.0 / 120.0;
    for (int step = 1; step <= 3; ++step) {
        run([&](gpu::Recorder& rec) { fluid.record_substep(rec, float(dt), step); });
        CHECK(first_bad_tag() == gpu::kNoTag);
        ref::pbf_substep(cfg, glm::dvec2(kDomain), B, params, P, S, dt);
        ref::pbf_substep(cfg, glm::dvec2(kDomain), B, plain, P_plain, S_plain, dt);
        const sph::ParticleData d = fluid.download_solver();
        REQUIRE(d.m.size() == n);
        double worst_x = 0, worst_v = 0, worst_theta = 0, worst_l = 0, l_max = 0, dx_max = 0, theta_max = 0;
        int pressed = 0, changed = 0;
        for (std::size_t i = 0; i < n; ++i) {
            l_max = std::max(l_max, std::abs(S.lambda_sum[i]));
            theta_max = std::max(theta_max, S.theta[i]);
            pressed += S.lambda_sum[i] < 0;
            changed += glm::length(P.v[i] - P_plain.v[i]) > 1e-3;
        }
        for (std::size_t i = 0; i < n; ++i) {
            worst_x = std::max(worst_x, glm::length(glm::dvec2(d.x[i]) - P.x[i]));
            worst_v = std::max(worst_v, glm::length(glm::dvec2(d.v[i]) - P.v[i]));
            worst_theta = std::max(worst_theta, std::abs(double(d.theta[i]) - S.theta[i]));
            worst_l = std::max(worst_l, std::abs(double(d.kappa[i]) - S.lambda_sum[i]) / l_max);
            // The constraint's own move: x* differs from x + dt v0 by the corrections.
            dx_max = std::max(dx_max, glm::length(P.x[i] - P_plain.x[i]));
        }
        double moved = 0;
        for (std::size_t i = 0; i < n; ++i) moved = std::max(moved, glm::length(P.a[i]) * dt);
        INFO("substep " << step << ": " << n << " particles, " << B.size() << " boundary particles, viscous "
                        << var.viscous << ", mu_f " << var.mu_f << ", tensile " << var.tensile << ", " << pressed
                        << " with lambda < 0, max |sum lambda| " << l_max << ", max theta " << theta_max
                        << ", max |dv| " << moved << " m/s, " << changed << " changed by friction or s_corr");
        INFO("worst: x " << worst_x << " m, v " << worst_v << " m/s, theta " << worst_theta << ", sum lambda "
                         << worst_l << " of max");
        CHECK(pressed > int(n) / 4);      // the constraints are exercised
        CHECK(moved > 0.05);              // and change the velocities by more than rounding
        if (var.mu_f > 0 || var.tensile > 0) CHECK(changed > 20);
        CHECK(worst_theta < 4e-5);
        CHECK(worst_l < 5e-5);
        CHECK(worst_v < 1e-4);
        CHECK(worst_x < 1.5e-6);
    }
}
