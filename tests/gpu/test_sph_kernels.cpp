// Every SPH pass on the GPU against the double-precision CPU reference (brute-force
// neighbours), particle by particle, on small multi-fluid systems.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <glm/geometric.hpp>

#include "support/gpu_fixture.hpp"
#include "support/sph.hpp"
#include "reference/sph_reference.hpp"
#include "sph/particle_fluid.hpp"

using namespace slosh;
namespace ref = slosh::reference::sph;
using slosh::test::to_reference;

namespace {

const glm::vec2 kDomain{1.0f, 0.7f};

// The three fluids (support/sph.hpp) with a box, a circle and a kill zone.
ParticleConfig three_fluids() {
    ParticleConfig c = test::three_fluids(kDomain);
    c.capacity = 1024;
    Obstacle box;
    box.min = {0.6f, 0.1f};
    box.max = {0.7f, 0.3f};
    Obstacle circle;
    circle.shape = Obstacle::Shape::Circle;
    circle.center = {0.3f, 0.45f};
    circle.radius = 0.08f;
    c.obstacles = {box, circle};
    c.kill_zones = {{{0.9f, 0.0f}, {1.0f, 0.1f}}};
    return c;
}

// Random particles: a jittered lattice (so densities are liquid-like) with clusters and a
// few dead slots.
std::vector<sph::NewParticle> random_particles(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> u(0, 1), jitter(-0.008, 0.008), vel(-1, 1);
    std::vector<sph::NewParticle> out;
    const double s = 0.025;
    for (int k = 0; int(out.size()) < n; ++k) {
        const int i = k % 36, j = k / 36;
        glm::dvec2 x{0.03 + i * s + jitter(rng), 0.03 + j * s + jitter(rng)};
        if (x.y > kDomain.y - 0.03) break;
        out.push_back({x, {vel(rng), vel(rng)}, 0.6 + 0.1 * u(rng), int(u(rng) * 3) % 3});
    }
    return out;
}

struct System {
    ParticleConfig cfg;
    sph::ParticleFluid fluid;
    System(gpu::Context& ctx, ParticleConfig c, const std::vector<sph::NewParticle>& particles)
        : cfg(std::move(c)), fluid(ctx, cfg, kDomain, {}) {
        fluid.import_now(fluid.allocate(particles, 0));
    }
};

double rel_err(double gpu, double ref, double scale) { return std::abs(gpu - ref) / scale; }

}  // namespace

TEST_CASE_METHOD(test::GpuFixture, "the GPU neighbour grid finds exactly the brute-force neighbours", "[kernels][sph]") {
    std::mt19937 rng(GENERATE(1, 2, 3));
    ParticleConfig cfg = three_fluids();
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<sph::NewParticle> particles;
    // Uniform random points plus a dense cluster: cells from empty to crowded.
    for (int k = 0; k < 500; ++k) particles.push_back({{u(rng) * kDomain.x, u(rng) * kDomain.y}, {0, 0}, 1.0, 0});
    for (int k = 0; k < 150; ++k) particles.push_back({{0.5 + 0.03 * u(rng), 0.2 + 0.03 * u(rng)}, {0, 0}, 1.0, 1});
    particles.push_back({{0.0, 0.0}, {0, 0}, 1.0, 2});                       // on the domain's corners
    particles.push_back({{kDomain.x, kDomain.y}, {0, 0}, 1.0, 2});
    System s(*ctx, cfg, particles);
    run([&](gpu::Recorder& rec) { s.fluid.record_bin(rec); });

    const sph::ParticleData d = s.fluid.download();
    const std::vector<std::uint32_t> start = s.fluid.download_cell_start(), count = s.fluid.download_cell_count(),
                                     sorted = s.fluid.download_sorted();
    const glm::ivec2 cells = s.fluid.cells();
    // Every particle appears exactly once, and each cell's indices ascend.
    std::vector<int> seen(d.m.size(), 0);
    for (std::size_t c = 0; c < start.size(); ++c)
        for (std::uint32_t k = start[c]; k < start[c] + count[c]; ++k) {
            ++seen.at(sorted.at(k));
            if (k > start[c]) CHECK(sorted[k - 1] < sorted[k]);
        }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));

    const ref::Particles rp = to_reference(d);
    const std::vector<std::vector<int>> brute = ref::neighbours(rp, double(cfg.h));
    int mismatches = 0;
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        const glm::ivec2 c0 = glm::clamp(glm::ivec2(glm::floor(d.x[i] / cfg.h)), glm::ivec2(0), cells - 1);
        std::vector<int> found;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const glm::ivec2 c = c0 + glm::ivec2(dx, dy);
                if (c.x < 0 || c.y < 0 || c.x >= cells.x || c.y >= cells.y) continue;
                const std::size_t ci = std::size_t(c.x + c.y * cells.x);
                for (std::uint32_t k = start[ci]; k < start[ci] + count[ci]; ++k) {
                    const int j = int(sorted[k]);
                    if (j != int(i) && glm::length(glm::dvec2(d.x[i]) - glm::dvec2(d.x[std::size_t(j)])) <= double(cfg.h))
                        found.push_back(j);
                }
            }
        std::sort(found.begin(), found.end());
        mismatches += found != brute[i];
    }
    CHECK(mismatches == 0);
}

TEST_CASE_METHOD(test::GpuFixture, "density and pressure match the reference for each equation of state", "[kernels][sph]") {
    const EquationOfState eos = GENERATE(EquationOfState::Linear, EquationOfState::Clamped, EquationOfState::Tait);
    std::mt19937 rng(4);
    ParticleConfig cfg = three_fluids();
    cfg.eos = eos;
    System s(*ctx, cfg, random_particles(rng, 700));
    run([&](gpu::Recorder& rec) {
        s.fluid.record_bin(rec);
        s.fluid.record_density(rec);
    });
    const sph::ParticleData d = s.fluid.download();
    ref::Particles rp = to_reference(d);
    ref::density(cfg, rp);
    double worst_rho = 0, worst_p = 0;
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        worst_rho = std::max(worst_rho, rel_err(d.rho[i], rp.rho[i], 1000.0));
        // Pressure k (rho - rho0) amplifies the density's float rounding by k: scale by k rho0.
        worst_p = std::max(worst_p, rel_err(d.p[i], rp.p[i], 400.0 * 1000.0));
    }
    CHECK(worst_rho < 1e-5);   // a sum of ~30 float terms: a few ulps of rho0
    CHECK(worst_p < 1e-5);
}

TEST_CASE_METHOD(test::GpuFixture, "forces match the reference: pressure, viscosity, surface and interface tension", "[kernels][sph]") {
    std::mt19937 rng(5);
    ParticleConfig cfg = three_fluids();
    cfg.eos = EquationOfState::Linear;   // negative pressures too
    System s(*ctx, cfg, random_particles(rng, 700));
    run([&](gpu::Recorder& rec) {
        s.fluid.record_bin(rec);
        s.fluid.record_density(rec);
        s.fluid.record_forces(rec);
    });
    const sph::ParticleData d = s.fluid.download();
    ref::Particles rp = to_reference(d);   // same densities and pressures as the GPU used
    ref::forces(cfg, rp);
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < d.m.size(); ++i) scale = std::max(scale, glm::length(rp.a[i]));
    for (std::size_t i = 0; i < d.m.size(); ++i) worst = std::max(worst, glm::length(glm::dvec2(d.a[i]) - rp.a[i]) / scale);
    INFO("largest |a| " << scale << ", worst relative difference " << worst);
    REQUIRE(scale > 10.0);   // the forces are not trivially small
    // The surface normal's direction near the 0.1/h threshold can flip in float: bound the
    // worst particle at 1e-3 of the largest acceleration, typical ones far below.
    CHECK(worst < 1e-3);
}

TEST_CASE_METHOD(test::GpuFixture, "integrate matches the reference with walls, obstacles and kill zones", "[kernels][sph]") {
    std::mt19937 rng(6);
    ParticleConfig cfg = three_fluids();
    cfg.restitution = 0.3f;
    cfg.friction = 0.2f;
    std::vector<sph::NewParticle> particles = random_particles(rng, 700);
    std::uniform_real_distribution<double> fast(-6, 6);
    for (auto& p : particles) p.v = {fast(rng), fast(rng)};   // many reach a wall or obstacle
    System s(*ctx, cfg, particles);
    sph::ParticleData before = s.fluid.download();
    run([&](gpu::Recorder& rec) {
        s.fluid.record_bin(rec);
        s.fluid.record_density(rec);
        s.fluid.record_forces(rec);
    });
    const sph::ParticleData mid = s.fluid.download();
    const float dt = 0.01f;
    run([&](gpu::Recorder& rec) { s.fluid.record_integrate(rec, dt); });
    const sph::ParticleData d = s.fluid.download();
    ref::Particles rp = to_reference(mid);
    ref::integrate(cfg, glm::dvec2(kDomain), rp, double(dt));
    double worst_x = 0, worst_v = 0;
    int killed_gpu = 0, killed_ref = 0;
    std::ostringstream report;
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        killed_gpu += d.m[i] == 0.0f;
        killed_ref += rp.m[i] == 0.0;
        worst_x = std::max(worst_x, glm::length(glm::dvec2(d.x[i]) - rp.x[i]));
        const double dv = glm::length(glm::dvec2(d.v[i]) - rp.v[i]);
        if (dv > 1e-3)
            report << ("particle ") << i << " at (" << d.x[i].x << ", " << d.x[i].y << ") from (" << mid.x[i].x << ", "
                                      << mid.x[i].y << "): v gpu (" << d.v[i].x << ", " << d.v[i].y << ") ref ("
                                      << rp.v[i].x << ", " << rp.v[i].y << ")\n";
        worst_v = std::max(worst_v, dv);
        CHECK(d.x[i].x >= 0.0f);
        CHECK(d.x[i].y >= 0.0f);
        CHECK(d.x[i].x <= kDomain.x);
        CHECK(d.x[i].y <= kDomain.y);
    }
    (void)before;
    CHECK(killed_gpu == killed_ref);
    CHECK(worst_x < 1e-5);   // metres: float rounding of positions ~1 m
    INFO(report.str());
    CHECK(worst_v < 1e-3);   // m/s: |v| up to ~10, |a dt| up to ~10
}

TEST_CASE_METHOD(test::GpuFixture, "eight fluids in one particle system match the reference", "[kernels][sph]") {
    ParticleConfig cfg = three_fluids();
    cfg.fluids.clear();
    for (int f = 0; f < kMaxFluidTypes; ++f)
        cfg.fluids.push_back({"fluid" + std::to_string(f), {0.1f * f, 0.5f, 1.0f - 0.1f * f}, 800.0f + 100.0f * f,
                              300.0f + 20.0f * f, 1.0f + 0.5f * f, f % 2 ? 0.5f : 0.0f, float(f)});
    std::mt19937 rng(8);
    std::vector<sph::NewParticle> particles = random_particles(rng, 700);
    for (std::size_t k = 0; k < particles.size(); ++k) particles[k].fluid = int(k % std::size_t(kMaxFluidTypes));
    System s(*ctx, cfg, particles);
    run([&](gpu::Recorder& rec) {
        s.fluid.record_bin(rec);
        s.fluid.record_density(rec);
        s.fluid.record_forces(rec);
    });
    const sph::ParticleData d = s.fluid.download();
    ref::Particles rp = to_reference(d);
    ref::forces(cfg, rp);
    std::vector<int> per_fluid(kMaxFluidTypes, 0);
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        ++per_fluid[d.fluid[i]];
        scale = std::max(scale, glm::length(rp.a[i]));
    }
    for (std::size_t i = 0; i < d.m.size(); ++i) worst = std::max(worst, glm::length(glm::dvec2(d.a[i]) - rp.a[i]) / scale);
    for (int n : per_fluid) CHECK(n > 50);   // every fluid is really in the system
    CHECK(worst < 1e-3);                     // as for three fluids
}
