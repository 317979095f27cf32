#include "support/sph.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "sph/kernels.hpp"

namespace slosh::test {

FluidType fluid(std::string name, double rho0, double k, double mu, double sigma, double colour) {
    FluidType f;
    f.name = std::move(name);
    f.rest_density = float(rho0);
    f.stiffness = float(k);
    f.viscosity = float(mu);
    f.surface_tension = float(sigma);
    f.interface_color = float(colour);
    return f;
}

ParticleConfig three_fluids(glm::vec2 domain) {
    ParticleConfig c;
    c.domain = domain;
    c.h = 0.05f;
    c.interface_tension = 2.0f;
    c.fluids = {{"water", {0, 0, 1}, 1000, 400, 1.0f, 0.5f, 0.0f},
                {"oil", {1, 1, 0}, 800, 300, 3.0f, 0.0f, 1.0f},
                {"brine", {0, 1, 0}, 1300, 500, 0.5f, 1.0f, 2.0f}};
    return c;
}

reference::sph::Particles to_reference(const sph::ParticleData& d) {
    reference::sph::Particles p;
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        p.push(glm::dvec2(d.x[i]), glm::dvec2(d.v[i]), double(d.m[i]), int(d.fluid[i]));
        p.rho[i] = d.rho[i];
        p.p[i] = d.p[i];
        p.a[i] = glm::dvec2(d.a[i]);
    }
    return p;
}

reference::sph::Particles to_reference(const std::vector<sph::NewParticle>& ps) {
    reference::sph::Particles p;
    for (const sph::NewParticle& q : ps)
        p.push(glm::dvec2(glm::vec2(q.x)), glm::dvec2(glm::vec2(q.v)), double(float(q.m)), q.fluid);
    return p;
}

reference::sph::Boundary to_reference(const sph::BoundaryParticles& b) {
    reference::sph::Boundary B;
    for (std::size_t k = 0; k < b.size(); ++k) {
        B.x.push_back(glm::dvec2(b.x[k]));
        B.v.push_back(glm::dvec2(b.v[k]));
        B.V.push_back(double(b.V[k]));
    }
    return B;
}

double distance(const Obstacle& o, glm::dvec2 x) {
    if (o.shape == Obstacle::Shape::Circle) return glm::length(x - glm::dvec2(o.center)) - double(o.radius);
    const glm::dvec2 c = 0.5 * (glm::dvec2(o.min) + glm::dvec2(o.max)), e = 0.5 * (glm::dvec2(o.max) - glm::dvec2(o.min));
    const glm::dvec2 q = glm::abs(x - c) - e;
    return glm::length(glm::max(q, glm::dvec2(0.0))) + std::min(std::max(q.x, q.y), 0.0);
}

std::vector<sph::NewParticle> jittered_two_fluid_lattice(const ParticleConfig& c, std::mt19937& rng, glm::dvec2 extent) {
    std::uniform_real_distribution<double> jitter(-0.002, 0.002), vel(-0.5, 0.5), u(0, 1);
    std::vector<sph::NewParticle> out;
    const double s = 0.96 * c.lattice();
    for (double y = 0.012; y < extent.y; y += s)
        for (double x = 0.012; x < extent.x; x += s) {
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
            const double m = sph::lattice_mass(c, fluid) * (0.9 + 0.2 * u(rng));
            out.push_back({p, {vel(rng), vel(rng)}, m, fluid});
        }
    return out;
}

SceneConfig scene_of(const ParticleConfig& pc, float dt) {
    SceneConfig s;
    s.name = "sph-physics";
    s.particles = pc;
    s.time.dt = dt;
    s.time.steps_per_frame = 1;
    s.render.width = s.render.height = 32;
    return s;
}

std::vector<P> particles(Simulation& sim) {
    const ParticleSnapshot s = sim.particle_snapshot();
    std::vector<P> out;
    for (std::size_t i = 0; i < s.count; ++i) {
        const float* r = &s.rows[i * 8];
        out.push_back({{r[0], r[1]}, {r[2], r[3]}, r[4], int(r[5]), r[6], r[7]});
    }
    return out;
}

double kinetic(const std::vector<P>& ps) {
    double e = 0;
    for (const P& p : ps) e += 0.5 * p.m * glm::dot(p.v, p.v);
    return e;
}

double max_speed(const std::vector<P>& ps) {
    double v = 0;
    for (const P& p : ps) v = std::max(v, glm::length(p.v));
    return v;
}

double total_mass(const std::vector<P>& ps) {
    double m = 0;
    for (const P& p : ps) m += p.m;
    return m;
}

bool finite(const P& p) {
    return std::isfinite(p.x.x) && std::isfinite(p.x.y) && std::isfinite(p.v.x) && std::isfinite(p.v.y) &&
           std::isfinite(p.rho) && std::isfinite(p.p);
}

}  // namespace slosh::test
