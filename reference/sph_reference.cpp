// CPU reference of the particle fluid: SPH after Müller, Charypar & Gross, "Particle-Based
// Fluid Simulation for Interactive Applications" (SCA 2003) and Müller, Solenthaler, Keiser &
// Gross, "Particle-Based Fluid-Fluid Interaction" (SCA 2005), with the 2D kernels, equations of
// state, boundary rule and pass order of docs/kernels.md ("Particle fluid").
//
// Plain loops in double precision and brute-force O(n^2) neighbour search on purpose: this is
// what the GPU kernels are checked against, particle by particle. Every sum over j runs over
// the live particles in ascending index order.
#include "reference/sph_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

namespace slosh::reference::sph {

namespace {

constexpr double kPi = std::numbers::pi;

glm::dvec2 dvec(glm::vec2 v) { return {double(v.x), double(v.y)}; }

bool live(const Particles& p, std::size_t i) { return p.m[i] != 0.0; }

bool within(glm::dvec2 d, double h) { return glm::dot(d, d) <= h * h; }

// docs/kernels.md "integrate": with d(x) < b the particle has been moved onto the skin; its
// velocity splits along the unit normal n into v_n and v_t, and only an approaching particle
// (v.n < 0) is changed: v <- (1 - friction) v_t - restitution v_n.
// Contact with a surface of normal n moving at `wall`: in the surface's frame (u = v - wall),
// an approaching particle keeps (1 - friction) of its tangential and reverses restitution of
// its normal velocity.
void respond(glm::dvec2& v, glm::dvec2 n, double restitution, double friction, glm::dvec2 wall = {0.0, 0.0}) {
    const glm::dvec2 u = v - wall;
    const double un = glm::dot(u, n);
    if (!(un < 0.0)) return;
    const glm::dvec2 u_n = un * n;
    const glm::dvec2 u_t = u - u_n;
    v = wall + (1.0 - friction) * u_t - restitution * u_n;
}

}  // namespace

// --- kernels (docs/kernels.md "Kernels", 2D normalisation) -------------------------------------

double Kernels::poly6(double r) const {
    if (r > h) return 0.0;
    const double q = h * h - r * r;
    return 4.0 / (kPi * std::pow(h, 8)) * q * q * q;
}

glm::dvec2 Kernels::grad_poly6(glm::dvec2 d) const {
    const double r2 = glm::dot(d, d);
    if (r2 > h * h) return {0.0, 0.0};
    const double q = h * h - r2;
    return (-24.0 / (kPi * std::pow(h, 8)) * q * q) * d;
}

double Kernels::lap_poly6(double r) const {
    if (r > h) return 0.0;
    const double r2 = r * r;
    return -48.0 / (kPi * std::pow(h, 8)) * (h * h - r2) * (h * h - 3.0 * r2);
}

double Kernels::spiky(double r) const {
    if (r > h) return 0.0;
    const double q = h - r;
    return 10.0 / (kPi * std::pow(h, 5)) * q * q * q;
}

glm::dvec2 Kernels::grad_spiky(glm::dvec2 d) const {
    const double r = glm::length(d);
    if (r > h || r == 0.0) return {0.0, 0.0};
    const double q = h - r;
    return (-30.0 / (kPi * std::pow(h, 5)) * q * q / r) * d;
}

double Kernels::lap_visc(double r) const {
    if (r > h) return 0.0;
    return 40.0 / (kPi * std::pow(h, 5)) * (h - r);
}

// --- particles ---------------------------------------------------------------------------------

void Particles::push(glm::dvec2 pos, glm::dvec2 vel, double mass, int f) {
    x.push_back(pos);
    v.push_back(vel);
    a.push_back({0.0, 0.0});
    m.push_back(mass);
    rho.push_back(0.0);
    p.push_back(0.0);
    fluid.push_back(f);
}

std::vector<std::vector<int>> neighbours(const Particles& p, double h) {
    std::vector<std::vector<int>> out(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!live(p, i)) continue;
        for (std::size_t j = 0; j < p.size(); ++j)
            if (j != i && live(p, j) && within(p.x[i] - p.x[j], h)) out[i].push_back(int(j));
    }
    return out;
}

// --- density and equation of state -------------------------------------------------------------

void density(const ParticleConfig& cfg, Particles& p) {
    const Kernels W{double(cfg.h)};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!live(p, i)) continue;
        double rho = 0.0;
        for (std::size_t j = 0; j < p.size(); ++j) {   // j includes i
            if (!live(p, j)) continue;
            const glm::dvec2 d = p.x[i] - p.x[j];
            if (within(d, W.h)) rho += p.m[j] * W.poly6(glm::length(d));
        }
        p.rho[i] = rho;

        const FluidType& fl = cfg.fluids[std::size_t(p.fluid[i])];
        const double rho0 = double(fl.rest_density), k = double(fl.stiffness);
        switch (cfg.eos) {
            case EquationOfState::Linear: p.p[i] = k * (rho - rho0); break;
            case EquationOfState::Clamped: p.p[i] = std::max(k * (rho - rho0), 0.0); break;
            case EquationOfState::Tait: {
                const double B = k * rho0 / 7.0;
                p.p[i] = B * (std::pow(rho / rho0, 7) - 1.0);
                break;
            }
        }
    }
}

// --- forces ------------------------------------------------------------------------------------

void forces(const ParticleConfig& cfg, Particles& p) {
    const Kernels W{double(cfg.h)};
    const double h = W.h;
    const double threshold = 0.1 / h;   // |n| above which a particle is on a surface
    const double sigma_I = double(cfg.interface_tension);
    const glm::dvec2 g = dvec(cfg.gravity);

    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!live(p, i)) continue;
        const FluidType& fi = cfg.fluids[std::size_t(p.fluid[i])];
        const double mu_i = double(fi.viscosity);
        const double sigma_i = double(fi.surface_tension);
        const bool surface = sigma_i > 0.0;
        const bool interface = sigma_I > 0.0;

        glm::dvec2 f_p{0.0}, f_v{0.0};
        glm::dvec2 n{0.0}, nI{0.0};   // colour-field gradients (plain and interface colour)
        double L = 0.0, LI = 0.0;     // colour-field Laplacians

        for (std::size_t j = 0; j < p.size(); ++j) {   // j includes i for the colour sums
            if (!live(p, j)) continue;
            const glm::dvec2 d = p.x[i] - p.x[j];
            if (!within(d, h)) continue;
            const double r = glm::length(d);
            const double vol_j = p.m[j] / p.rho[j];

            if (surface || interface) {
                const glm::dvec2 gw = W.grad_poly6(d);   // 0 at j = i
                const double lw = W.lap_poly6(r);
                if (surface) {
                    n += vol_j * gw;
                    L += vol_j * lw;
                }
                if (interface) {
                    const double c_j = double(cfg.fluids[std::size_t(p.fluid[j])].interface_color);
                    nI += vol_j * c_j * gw;
                    LI += vol_j * c_j * lw;
                }
            }
            if (j == i) continue;

            // Pressure, Müller 2003 eq. 10: symmetric (p_i + p_j) / (2 rho_j), spiky gradient.
            f_p -= p.m[j] * (p.p[i] + p.p[j]) / (2.0 * p.rho[j]) * W.grad_spiky(d);

            // Viscosity with the pairwise mean viscosity of Müller 2005.
            const double mu_j = double(cfg.fluids[std::size_t(p.fluid[j])].viscosity);
            f_v += (0.5 * (mu_i + mu_j)) * vol_j * W.lap_visc(r) * (p.v[j] - p.v[i]);
        }

        glm::dvec2 f_s{0.0}, f_I{0.0};
        if (surface) {
            const double len = glm::length(n);
            if (len > threshold) f_s = (-sigma_i * L / len) * n;
        }
        if (interface) {
            const double len = glm::length(nI);
            if (len > threshold) f_I = (-sigma_I * LI / len) * nI;
        }

        p.a[i] = (f_p + f_v + f_s + f_I) / p.rho[i] + g;
    }
}

// --- boundaries --------------------------------------------------------------------------------

double obstacle_distance(const Obstacle& o, glm::dvec2 x, glm::dvec2* gradient) {
    glm::dvec2 grad{0.0, 1.0};
    double dist = 0.0;
    if (o.shape == Obstacle::Shape::Circle) {
        const glm::dvec2 rel = x - dvec(o.center);
        const double len = glm::length(rel);
        dist = len - double(o.radius);
        if (len > 0.0) grad = rel / len;   // at the centre itself: straight up
    } else {
        const glm::dvec2 lo = dvec(o.min), hi = dvec(o.max);
        const glm::dvec2 c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
        const glm::dvec2 rel = x - c;
        const glm::dvec2 sgn{rel.x < 0.0 ? -1.0 : 1.0, rel.y < 0.0 ? -1.0 : 1.0};
        const glm::dvec2 q = glm::abs(rel) - half;   // > 0: outside that pair of faces
        if (q.x > 0.0 && q.y > 0.0) {                // outside, nearest to a corner
            dist = glm::length(q);
            grad = sgn * q / dist;
        } else if (q.x > q.y) {                      // nearest face is left/right (ties: bottom/top)
            dist = q.x;
            grad = {sgn.x, 0.0};
        } else {                                     // nearest face is bottom/top
            dist = q.y;
            grad = {0.0, sgn.y};
        }
    }
    if (gradient) *gradient = grad;
    return dist;
}

void integrate(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt) {
    integrate(cfg, domain, p, dt, {});
}

void integrate(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt,
               const std::vector<glm::dvec2>& obstacle_velocity) {
    const double b = skin(cfg);
    const double e = double(cfg.restitution), fr = double(cfg.friction);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!live(p, i)) continue;
        glm::dvec2& x = p.x[i];
        glm::dvec2& v = p.v[i];

        // Semi-implicit (symplectic) Euler.
        v += dt * p.a[i];
        x += dt * v;

        // Obstacles, in scene order, one pass.
        for (std::size_t k = 0; k < cfg.obstacles.size(); ++k) {
            glm::dvec2 n;
            const double d = obstacle_distance(cfg.obstacles[k], x, &n);
            if (d < b) {
                x += (b - d) * n;
                respond(v, n, e, fr, k < obstacle_velocity.size() ? obstacle_velocity[k] : glm::dvec2{0.0, 0.0});
            }
        }

        // Domain walls last, so no particle ever leaves [b, L - b]: d is the distance to the
        // wall and the normal is the axis; the position is set exactly onto the skin.
        if (x.x < b) { x.x = b; respond(v, {1.0, 0.0}, e, fr); }
        if (domain.x - x.x < b) { x.x = domain.x - b; respond(v, {-1.0, 0.0}, e, fr); }
        if (x.y < b) { x.y = b; respond(v, {0.0, 1.0}, e, fr); }
        if (domain.y - x.y < b) { x.y = domain.y - b; respond(v, {0.0, -1.0}, e, fr); }

        // Kill zones (closed boxes).
        for (const KillZone& k : cfg.kill_zones) {
            const glm::dvec2 lo = dvec(k.min), hi = dvec(k.max);
            if (x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y) {
                p.m[i] = 0.0;
                break;
            }
        }
    }
}

void step(const ParticleConfig& cfg, glm::dvec2 domain, Particles& p, double dt) {
    density(cfg, p);
    forces(cfg, p);
    integrate(cfg, domain, p, dt);
}

// --- helpers -----------------------------------------------------------------------------------

double lattice_mass(double rho0, double s, double h) {
    const Kernels W{h};
    const int n = int(std::ceil(h / s)) + 1;
    double sum = 0.0;
    for (int b = -n; b <= n; ++b)
        for (int a = -n; a <= n; ++a) {
            const glm::dvec2 d{a * s, b * s};
            if (within(d, h)) sum += W.poly6(glm::length(d));
        }
    return rho0 / sum;
}

double adaptive_dt(const ParticleConfig& cfg, const Particles& p) {
    const double h = double(cfg.h);
    // The viscous condition must hold at the smallest density a particle can have: alone, it
    // sums only its own mass, rho_self = m W(0) with m the lattice mass.
    const Kernels W{h};
    double c_max = 0.0, rho_self_min = std::numeric_limits<double>::infinity(), mu_max = 0.0;
    for (const FluidType& f : cfg.fluids) {
        c_max = std::max(c_max, std::sqrt(double(f.stiffness)));
        const double m = lattice_mass(double(f.rest_density), double(cfg.lattice()), h);
        rho_self_min = std::min(rho_self_min, m * W.poly6(0.0));
        mu_max = std::max(mu_max, double(f.viscosity));
    }
    double v_max = 0.0, a_max = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!live(p, i)) continue;
        v_max = std::max(v_max, glm::length(p.v[i]));
        a_max = std::max(a_max, glm::length(p.a[i]));
    }
    double dt = std::numeric_limits<double>::infinity();
    if (c_max + v_max > 0.0) dt = std::min(dt, double(cfg.cfl) * h / (c_max + v_max));
    if (mu_max > 0.0) dt = std::min(dt, 0.125 * h * h * rho_self_min / mu_max);
    if (a_max > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / a_max));
    return dt;
}

double kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.m[i] * glm::dot(p.v[i], p.v[i]);
    return e;
}

double potential_energy(const Particles& p, glm::dvec2 gravity) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) e -= p.m[i] * glm::dot(gravity, p.x[i]);
    return e;
}

glm::dvec2 momentum(const Particles& p) {
    glm::dvec2 s{0.0};
    for (std::size_t i = 0; i < p.size(); ++i) s += p.m[i] * p.v[i];
    return s;
}

}  // namespace slosh::reference::sph
