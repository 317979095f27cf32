// The single-thread float CPU SPH (bench/cpu_sph.*, the CPU baseline of `slosh-bench
// sph`) against the double-precision brute-force reference, one substep on ~300 particles of
// three fluids with surface and interface tension, obstacles, walls, a kill zone, dead slots.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "reference/sph_reference.hpp"
#include "bench/cpu_sph.hpp"
#include "support/sph.hpp"

using namespace slosh;
namespace ref = slosh::reference::sph;
using slosh::test::to_reference;

namespace {

const glm::vec2 kDomain{0.6f, 0.5f};

ParticleConfig config(EquationOfState eos) {
    ParticleConfig c = test::three_fluids(kDomain);
    c.eos = eos;
    c.restitution = 0.3f;
    c.friction = 0.2f;
    Obstacle box;
    box.min = {0.42f, 0.05f};
    box.max = {0.5f, 0.2f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.2f, 0.3f};
    circle.radius = 0.06f;
    c.obstacles = {box, circle};
    c.kill_zones = {{{0.5f, 0.0f}, {0.6f, 0.08f}}};
    return c;
}

// A jittered lattice (liquid-like densities) of 20 x 15 = 300 particles over most of the
// domain, fast random velocities (many reach a wall or obstacle in one substep), random
// masses and fluids, a few dead slots.
std::vector<sph::NewParticle> particles(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1), jitter(-0.008, 0.008), vel(-5, 5);
    std::vector<sph::NewParticle> out;
    const double s = 0.028;
    for (int j = 0; j < 15; ++j)
        for (int i = 0; i < 20; ++i) {
            const glm::dvec2 x{0.02 + i * s + jitter(rng), 0.02 + j * s + jitter(rng)};
            const double m = (i * 15 + j) % 37 == 5 ? 0.0 : 0.6 + 0.1 * u(rng);
            out.push_back({x, {vel(rng), vel(rng)}, m, int(u(rng) * 3) % 3});
        }
    return out;
}

}  // namespace

TEST_CASE("the CPU float SPH matches the double reference over one substep", "[sph][cpu]") {
    const EquationOfState eos = GENERATE(EquationOfState::Linear, EquationOfState::Clamped, EquationOfState::Tait);
    const ParticleConfig cfg = config(eos);
    std::mt19937 rng(11);
    const std::vector<sph::NewParticle> ps = particles(rng);
    REQUIRE(ps.size() == 300);

    bench::CpuSph cpu(cfg, kDomain);
    cpu.add(ps);
    ref::Particles rp = to_reference(ps);   // the same float inputs, in double

    // Density and pressure.
    cpu.bin();
    cpu.density();
    ref::density(cfg, rp);
    double worst_rho = 0, worst_p = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (rp.m[i] == 0.0) continue;
        worst_rho = std::max(worst_rho, std::abs(cpu.rho[i] - rp.rho[i]) / 1000.0);
        // k (rho - rho0) amplifies the density's float rounding by k: scale by k rho0
        // (Tait: by 7 k rho0 / 7 (rho/rho0)^6, still ~k rho0 at these densities).
        worst_p = std::max(worst_p, std::abs(cpu.p[i] - rp.p[i]) / (500.0 * 1000.0));
    }
    INFO("worst density error / rho0 " << worst_rho << ", pressure error / (k rho0) " << worst_p);
    CHECK(worst_rho < 1e-5);   // a sum of ~20 float terms: a few ulps of rho0 (measured 9.4e-7)
    CHECK(worst_p < 1e-5);

    // Forces, each side from its own densities and pressures (float errors compound).
    cpu.forces();
    ref::forces(cfg, rp);
    double scale = 0, worst_a = 0, typical = 0;
    int live = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (rp.m[i] != 0.0) scale = std::max(scale, glm::length(rp.a[i]));
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (rp.m[i] == 0.0) continue;
        const double e = glm::length(glm::dvec2(cpu.a[i]) - rp.a[i]) / scale;
        worst_a = std::max(worst_a, e);
        typical += e;
        ++live;
    }
    typical /= live;
    INFO("largest |a| " << scale << ", worst relative difference " << worst_a << ", mean " << typical);
    REQUIRE(scale > 10.0);   // the forces are not trivially small
    // Float sums of pressure terms that cancel (|terms| up to ~10x |a|) and a surface normal
    // that may sit near the 0.1/h threshold: worst particle within 1e-4 of the largest |a|,
    // typical ones within 1e-5 (measured: worst <= 1.5e-6, mean <= 3.4e-7 for the three EOS).
    CHECK(worst_a < 1e-4);
    CHECK(typical < 1e-5);

    // Integrate from the same accelerations.
    const float dt = 0.01f;
    ref::Particles rq = rp;
    for (std::size_t i = 0; i < ps.size(); ++i) rq.a[i] = glm::dvec2(cpu.a[i]);
    cpu.integrate(dt);
    ref::integrate(cfg, glm::dvec2(kDomain), rq, double(dt));
    double worst_x = 0, worst_v = 0;
    int killed_cpu = 0, killed_ref = 0, dead = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        dead += ps[i].m == 0.0;
        killed_cpu += cpu.m[i] == 0.0f;
        killed_ref += rq.m[i] == 0.0;
        worst_x = std::max(worst_x, glm::length(glm::dvec2(cpu.x[i]) - rq.x[i]));
        worst_v = std::max(worst_v, glm::length(glm::dvec2(cpu.v[i]) - rq.v[i]));
        CHECK((cpu.x[i].x >= 0.0f && cpu.x[i].y >= 0.0f && cpu.x[i].x <= kDomain.x && cpu.x[i].y <= kDomain.y));
    }
    INFO("worst |dx| " << worst_x << " m, worst |dv| " << worst_v << " m/s");
    CHECK(killed_cpu == killed_ref);
    CHECK(killed_cpu > dead);   // the kill zone took some
    CHECK(worst_x < 1e-6);      // metres: float rounding of positions ~0.5 m (measured <= 1.1e-7)
    CHECK(worst_v < 1e-4);      // m/s: |v| up to ~10, |a dt| up to ~100 (measured <= 1.4e-5)
}

TEST_CASE("the CPU SPH's cell list covers a lattice at rest: density rho0, no net force", "[sph][cpu]") {
    // A full lattice block has the rest density inside (lattice mass, docs/kernels.md); with
    // the cell list every interior particle must find all its neighbours to reach it.
    ParticleConfig cfg;
    cfg.h = 0.04f;
    cfg.fluids = {{"water", {0, 0, 1}, 1000, 200, 1.0f, 0.0f, 0.0f}};
    cfg.blocks = {{{0.0f, 0.0f}, {0.6f, 0.4f}, 0, {0.0f, 0.0f}}};
    const glm::vec2 domain{0.6f, 0.4f};
    bench::CpuSph cpu(cfg, domain);
    cpu.add(sph::block_particles(cfg));
    REQUIRE(cpu.size() == 30 * 20);
    cpu.bin();
    cpu.density();
    cpu.forces();
    double worst = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        const glm::vec2 x = cpu.x[i];
        if (x.x < 0.05f || x.y < 0.05f || x.x > 0.55f || x.y > 0.35f) continue;   // > h from the edges
        worst = std::max(worst, std::abs(double(cpu.rho[i]) / 1000.0 - 1.0));
        CHECK(std::abs(cpu.a[i].x) < 1e-2f);                   // gravity only
        CHECK(std::abs(cpu.a[i].y + 9.81f) < 1e-2f);
    }
    INFO("worst interior |rho/rho0 - 1| " << worst);
    CHECK(worst < 1e-5);   // float sum of ~13 terms (measured 9.8e-7)
}
