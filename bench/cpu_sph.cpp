#include "bench/cpu_sph.hpp"

#include "geometry/distance.hpp"
#include "sph/kernels.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace slosh::bench {

namespace {

constexpr std::uint32_t kDead = 0xffffffffu;

// The velocity after contact with a surface of unit normal n: only an approaching particle
// (v.n < 0) changes, v <- (1 - friction) v_t - restitution v_n.
glm::vec2 respond(glm::vec2 v, glm::vec2 n, float restitution, float friction) {
    const float vn = glm::dot(v, n);
    if (!(vn < 0.0f)) return v;
    const glm::vec2 vt = v - vn * n;
    return (1.0f - friction) * vt - restitution * vn * n;
}

}  // namespace

CpuSph::CpuSph(const ParticleConfig& cfg, glm::vec2 domain) : cfg_(cfg), domain_(domain) {
    cells_ = glm::ivec2(std::max(1, int(std::ceil(domain.x / cfg.h))), std::max(1, int(std::ceil(domain.y / cfg.h))));
    const sph::KernelConstants k(cfg.h);   // constants in double, used in float (as the GPU)
    h_ = cfg.h;
    h2_ = cfg.h * cfg.h;
    poly6_ = float(k.poly6);
    grad_poly6_ = float(k.grad_poly6);
    lap_poly6_ = float(k.lap_poly6);
    grad_spiky_ = float(k.grad_spiky);
    lap_visc_ = float(k.lap_visc);
    skin_ = 0.1f * cfg.h;
    for (const FluidType& f : cfg.fluids) {
        rest_density_.push_back(f.rest_density);
        stiffness_.push_back(f.stiffness);
        viscosity_.push_back(f.viscosity);
        surface_tension_.push_back(f.surface_tension);
        interface_color_.push_back(f.interface_color);
        surface_ = surface_ || f.surface_tension > 0.0f;
        viscous_ = viscous_ || f.viscosity > 0.0f;
    }
    interface_ = cfg.interface_tension > 0.0f;
    cell_start_.assign(std::size_t(cells_.x) * std::size_t(cells_.y) + 1, 0);
}

void CpuSph::add(const std::vector<sph::NewParticle>& particles) {
    for (const sph::NewParticle& q : particles) {
        x.push_back(glm::vec2(q.x));
        v.push_back(glm::vec2(q.v));
        a.push_back(glm::vec2(0.0f));
        m.push_back(float(q.m));
        rho.push_back(0.0f);
        p.push_back(0.0f);
        fluid.push_back(std::uint32_t(q.fluid));
    }
}

std::uint32_t CpuSph::cell_of(glm::vec2 pos) const {
    const int cx = std::clamp(int(std::floor(pos.x / h_)), 0, cells_.x - 1);
    const int cy = std::clamp(int(std::floor(pos.y / h_)), 0, cells_.y - 1);
    return std::uint32_t(cx + cy * cells_.x);
}

void CpuSph::substep(float dt) {
    bin();
    density();
    forces();
    integrate(dt);
}

// Counting sort into cells: count, exclusive prefix sum, scatter in ascending index (so each
// cell's indices come out ascending), then gather the particle data into that order.
void CpuSph::bin() {
    const std::size_t n = size();
    cell_.resize(n);
    std::fill(cell_start_.begin(), cell_start_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) {
        if (m[i] <= 0.0f) {
            cell_[i] = kDead;
            continue;
        }
        cell_[i] = cell_of(x[i]);
        ++cell_start_[cell_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    const std::size_t live = cell_start_.back();
    sorted_.resize(live);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t c = cell_[i];
        if (c == kDead) continue;
        sorted_[cell_start_[c]++] = std::uint32_t(i);   // cell_start_[c] advances as c fills
    }
    // After the scatter cell_start_[c] is the end of cell c = the start of c + 1: shift back.
    for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;

    sx_.resize(live);
    sv_.resize(live);
    sm_.resize(live);
    sfluid_.resize(live);
    srho_.resize(live);
    sp_.resize(live);
    svisc_.resize(live);
    scolor_.resize(live);
    for (std::size_t k = 0; k < live; ++k) {
        const std::uint32_t i = sorted_[k];
        sx_[k] = x[i];
        sv_[k] = v[i];
        sm_[k] = m[i];
        sfluid_[k] = fluid[i];
        svisc_[k] = viscosity_[fluid[i]];
        scolor_[k] = interface_color_[fluid[i]];
    }
}

// Visits the neighbour candidates of a particle in cell (cx, cy): for each of the 3 rows,
// the contiguous sorted range of its 3 (clamped) cells. body(k) for each candidate k.
#define CPU_SPH_NEIGHBOURS(cx, cy, body)                                                   \
    {                                                                                      \
        const int x0_ = std::max(cx - 1, 0), x1_ = std::min(cx + 1, cells_.x - 1);         \
        const int y0_ = std::max(cy - 1, 0), y1_ = std::min(cy + 1, cells_.y - 1);         \
        for (int y_ = y0_; y_ <= y1_; ++y_) {                                              \
            const std::uint32_t b_ = cell_start_[std::size_t(x0_ + y_ * cells_.x)];        \
            const std::uint32_t e_ = cell_start_[std::size_t(x1_ + y_ * cells_.x) + 1];    \
            for (std::uint32_t k_ = b_; k_ < e_; ++k_) { body(k_); }                       \
        }                                                                                  \
    }

void CpuSph::density() {
    const int W = cells_.x;
    for (int cy = 0; cy < cells_.y; ++cy)
        for (int cx = 0; cx < W; ++cx) {
            const std::size_t c = std::size_t(cx + cy * W);
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                const glm::vec2 xi = sx_[k];
                float r = 0.0f;
                auto visit = [&](std::uint32_t j) {
                    const glm::vec2 d = xi - sx_[j];
                    const float q = h2_ - (d.x * d.x + d.y * d.y);
                    if (q > 0.0f) r += sm_[j] * (poly6_ * q * q * q);
                };
                CPU_SPH_NEIGHBOURS(cx, cy, visit);
                const std::uint32_t f = sfluid_[k];
                const float rho0 = rest_density_[f], kf = stiffness_[f];
                float pr;
                switch (cfg_.eos) {
                    case EquationOfState::Tait: pr = kf * rho0 / 7.0f * (std::pow(r / rho0, 7.0f) - 1.0f); break;
                    case EquationOfState::Clamped: pr = std::max(kf * (r - rho0), 0.0f); break;
                    default: pr = kf * (r - rho0); break;
                }
                srho_[k] = r;
                sp_[k] = pr;
                rho[sorted_[k]] = r;
                p[sorted_[k]] = pr;
            }
        }
}

void CpuSph::forces() {
    const int W = cells_.x;
    const float threshold = 0.1f / h_;
    const glm::vec2 g = cfg_.gravity;
    const bool colour = surface_ || interface_;
    for (int cy = 0; cy < cells_.y; ++cy)
        for (int cx = 0; cx < W; ++cx) {
            const std::size_t c = std::size_t(cx + cy * W);
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                const glm::vec2 xi = sx_[k], vi = sv_[k];
                const float rho_i = srho_[k], p_i = sp_[k], mu_i = svisc_[k];
                glm::vec2 fp(0.0f), fv(0.0f), n(0.0f), nI(0.0f);
                float L = 0.0f, LI = 0.0f;
                auto visit = [&](std::uint32_t j) {
                    const glm::vec2 d = xi - sx_[j];
                    const float r2 = d.x * d.x + d.y * d.y;
                    if (!(r2 < h2_)) return;
                    const float r = std::sqrt(r2);
                    const float vol = sm_[j] / srho_[j];
                    if (j != k) {
                        if (r > 0.0f) {
                            const float hr = h_ - r;
                            const glm::vec2 grad = (grad_spiky_ * hr * hr / r) * d;
                            fp -= (sm_[j] * (p_i + sp_[j]) / (2.0f * srho_[j])) * grad;
                        }
                        if (viscous_) {
                            const float mu = 0.5f * (mu_i + svisc_[j]);
                            fv += (mu * vol * lap_visc_ * (h_ - r)) * (sv_[j] - vi);
                        }
                    }
                    if (colour) {
                        const float q = h2_ - r2;
                        const glm::vec2 grad = (grad_poly6_ * q * q) * d;
                        const float lap = lap_poly6_ * q * (h2_ - 3.0f * r2);
                        if (surface_) {
                            n += vol * grad;
                            L += vol * lap;
                        }
                        if (interface_) {
                            const float cj = scolor_[j];
                            nI += (vol * cj) * grad;
                            LI += vol * cj * lap;
                        }
                    }
                };
                CPU_SPH_NEIGHBOURS(cx, cy, visit);
                glm::vec2 f = fp + fv;
                const float sigma = surface_tension_[sfluid_[k]];
                if (surface_ && sigma > 0.0f) {
                    const float len = glm::length(n);
                    if (len > threshold) f -= (sigma * L / len) * n;
                }
                if (interface_) {
                    const float len = glm::length(nI);
                    if (len > threshold) f -= (cfg_.interface_tension * LI / len) * nI;
                }
                a[sorted_[k]] = f / rho_i + g;
            }
        }
}

#undef CPU_SPH_NEIGHBOURS

void CpuSph::integrate(float dt) {
    const float e = cfg_.restitution, fr = cfg_.friction;
    const glm::vec2 lo(skin_), hi = domain_ - glm::vec2(skin_);
    float vmax2 = 0.0f, amax2 = 0.0f;
    for (std::size_t i = 0; i < size(); ++i) {
        if (m[i] <= 0.0f) continue;
        const glm::vec2 ai = a[i];
        glm::vec2 vi = v[i] + dt * ai;
        glm::vec2 xi = x[i] + dt * vi;
        for (const Obstacle& o : cfg_.obstacles) {
            glm::vec2 nrm;
            const float d = geometry::signed_distance(o, xi, &nrm);
            if (d < skin_) {
                xi += (skin_ - d) * nrm;
                vi = respond(vi, nrm, e, fr);
            }
        }
        // Domain walls last, so no particle ever leaves the box.
        if (xi.x < lo.x) vi = respond(vi, {1.0f, 0.0f}, e, fr);
        if (xi.x > hi.x) vi = respond(vi, {-1.0f, 0.0f}, e, fr);
        if (xi.y < lo.y) vi = respond(vi, {0.0f, 1.0f}, e, fr);
        if (xi.y > hi.y) vi = respond(vi, {0.0f, -1.0f}, e, fr);
        xi = glm::clamp(xi, lo, hi);
        x[i] = xi;
        v[i] = vi;
        vmax2 = std::max(vmax2, glm::dot(vi, vi));
        amax2 = std::max(amax2, glm::dot(ai, ai));
        for (const KillZone& kz : cfg_.kill_zones)
            if (xi.x >= kz.min.x && xi.y >= kz.min.y && xi.x <= kz.max.x && xi.y <= kz.max.y) {
                m[i] = 0.0f;
                break;
            }
    }
    max_speed = std::sqrt(vmax2);
    max_accel = std::sqrt(amax2);
}

}  // namespace slosh::bench
