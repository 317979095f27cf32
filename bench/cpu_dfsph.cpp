#include "bench/cpu_dfsph.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/distance.hpp"
#include "sph/kernels.hpp"

namespace slosh::bench {

namespace {

constexpr float kPi = 3.14159265358979f;

// Only an approaching particle (v.n < 0) changes: it loses its normal velocity.
void stop_normal(glm::vec2& v, glm::vec2 n) {
    const float vn = glm::dot(v, n);
    if (vn < 0.0f) v -= vn * n;
}

}  // namespace

CpuDfsph::CpuDfsph(const ParticleConfig& cfg, glm::vec2 domain, const sph::BoundaryParticles& boundary)
    : cfg_(cfg), domain_(domain), bx_(boundary.x), bv_(boundary.v), bV_(boundary.V) {
    h_ = cfg.h;
    h2_ = cfg.h * cfg.h;
    wendland_ = cfg.kernel == ParticleKernel::Wendland;
    sigma_ = wendland_ ? 7.0f / (kPi * h2_) : 40.0f / (7.0f * kPi * h2_);
    skin_ = 0.1f * cfg.h;
    eta2_ = 0.01f * h2_;
    // The engine's floor on D: 1e-6 of a full lattice's (only a lone particle ever meets it).
    d_floor_ = float(1e-6 * sph::pbf_lattice_denominator(cfg) * sph::lattice_volume(cfg.kernel, cfg.lattice(), cfg.h));
    for (const FluidType& f : cfg.fluids) {
        rest_density_.push_back(f.rest_density);
        viscosity_.push_back(f.viscosity);
        viscous_ = viscous_ || f.viscosity > 0.0f;
    }
    // Cells of size h over the domain and the boundary layers outside it.
    glm::vec2 lo(0.0f), hi = domain;
    for (glm::vec2 b : bx_) {
        lo = glm::min(lo, b);
        hi = glm::max(hi, b);
    }
    origin_ = lo - glm::vec2(h_);
    cells_ = glm::ivec2(glm::ceil((hi - origin_) / h_)) + 2;
}

void CpuDfsph::add(const std::vector<sph::NewParticle>& particles) {
    for (const sph::NewParticle& q : particles) {
        x.push_back(glm::vec2(q.x));
        v.push_back(glm::vec2(q.v));
        m.push_back(float(q.m));
        fluid.push_back(std::uint32_t(q.fluid));
        V0.push_back(float(q.m) / rest_density_[std::size_t(q.fluid)]);
        theta.push_back(1.0f);
        D.push_back(0.0f);
        kappa.push_back(0.0f);
        kappa_v.push_back(0.0f);
    }
    valid_ = false;
}

float CpuDfsph::max_speed() const {
    float s = 0.0f;
    for (glm::vec2 u : v) s = std::max(s, glm::length(u));
    return s;
}

float CpuDfsph::W(float r) const {
    const float q = r / h_;
    if (q >= 1.0f) return 0.0f;
    const float t = 1.0f - q;
    if (wendland_) return sigma_ * t * t * t * t * (1.0f + 4.0f * q);
    return q <= 0.5f ? sigma_ * (6.0f * q * q * q - 6.0f * q * q + 1.0f) : 2.0f * sigma_ * t * t * t;
}

float CpuDfsph::dW(float r) const {
    const float q = r / h_;
    if (q >= 1.0f) return 0.0f;
    const float t = 1.0f - q;
    if (wendland_) return -20.0f * sigma_ / h_ * q * t * t * t;
    return q <= 0.5f ? sigma_ / h_ * (18.0f * q * q - 12.0f * q) : -6.0f * sigma_ / h_ * t * t;
}

void CpuDfsph::lists() {
    const std::size_t n = x.size(), nbnd = bx_.size();
    const std::size_t ncells = std::size_t(cells_.x) * std::size_t(cells_.y);
    auto cell_of = [&](glm::vec2 p) {
        const glm::ivec2 c = glm::clamp(glm::ivec2(glm::floor((p - origin_) / h_)), glm::ivec2(0), cells_ - 1);
        return std::size_t(c.y) * std::size_t(cells_.x) + std::size_t(c.x);
    };
    // Counting sort of fluid and boundary particles together.
    cell_start_.assign(ncells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of(x[i]) + 1];
    for (std::size_t b = 0; b < nbnd; ++b) ++cell_start_[cell_of(bx_[b]) + 1];
    for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    sorted_.resize(n + nbnd);
    for (std::size_t i = 0; i < n; ++i) sorted_[cell_fill_[cell_of(x[i])]++] = std::uint32_t(i);
    for (std::size_t b = 0; b < nbnd; ++b) sorted_[cell_fill_[cell_of(bx_[b])]++] = std::uint32_t(n + b);

    nf_start_.assign(n + 1, 0);
    nb_start_.assign(n + 1, 0);
    nf_j_.clear();
    nf_g_.clear();
    nf_w_.clear();
    nb_b_.clear();
    nb_g_.clear();
    nb_w_.clear();
    theta.assign(n, 0.0f);
    D.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec2 xi = x[i];
        const glm::ivec2 c = glm::clamp(glm::ivec2(glm::floor((xi - origin_) / h_)), glm::ivec2(0), cells_ - 1);
        float th = V0[i] * W(0.0f), sum = 0.0f;
        glm::vec2 gf(0.0f), gb(0.0f);
        for (int cy = std::max(0, c.y - 1); cy <= std::min(cells_.y - 1, c.y + 1); ++cy) {
            // The three cells of a row are one contiguous range of the sort.
            const std::size_t row = std::size_t(cy) * std::size_t(cells_.x);
            const std::uint32_t begin = cell_start_[row + std::size_t(std::max(0, c.x - 1))];
            const std::uint32_t end = cell_start_[row + std::size_t(std::min(cells_.x - 1, c.x + 1)) + 1];
            for (std::uint32_t k = begin; k < end; ++k) {
                const std::uint32_t s = sorted_[k];
                if (s < n) {
                    if (s == i) continue;
                    const glm::vec2 d = xi - x[s];
                    const float r2 = glm::dot(d, d);
                    if (r2 >= h2_) continue;
                    const float r = std::sqrt(r2), w = W(r);
                    const glm::vec2 g = r > 0.0f ? (dW(r) / r) * d : glm::vec2(0.0f);
                    nf_j_.push_back(s);
                    nf_g_.push_back(g);
                    nf_w_.push_back(w);
                    th += V0[s] * w;
                    gf += V0[s] * g;
                    sum += V0[s] * glm::dot(g, g) / rest_density_[fluid[s]];
                } else {
                    const std::size_t b = s - n;
                    const glm::vec2 d = xi - bx_[b];
                    const float r2 = glm::dot(d, d);
                    if (r2 >= h2_) continue;
                    const float r = std::sqrt(r2), w = W(r);
                    const glm::vec2 g = r > 0.0f ? (dW(r) / r) * d : glm::vec2(0.0f);
                    nb_b_.push_back(std::uint32_t(b));
                    nb_g_.push_back(g);
                    nb_w_.push_back(w);
                    th += bV_[b] * w;
                    gb += bV_[b] * g;
                }
            }
        }
        nf_start_[i + 1] = std::uint32_t(nf_j_.size());
        nb_start_[i + 1] = std::uint32_t(nb_b_.size());
        theta[i] = th;
        const float d = glm::dot(gf + gamma_ * gb, gf + gb) / rest_density_[fluid[i]] + V0[i] * sum;
        D[i] = std::max(d, d_floor_);
    }
    valid_ = true;
}

float CpuDfsph::divergence(std::size_t i) const {
    float d = 0.0f;
    for (std::uint32_t q = nf_start_[i]; q < nf_start_[i + 1]; ++q) d += V0[nf_j_[q]] * glm::dot(v[i] - v[nf_j_[q]], nf_g_[q]);
    for (std::uint32_t q = nb_start_[i]; q < nb_start_[i + 1]; ++q) d += bV_[nb_b_[q]] * glm::dot(v[i] - bv_[nb_b_[q]], nb_g_[q]);
    return d;
}

void CpuDfsph::apply(const std::vector<float>& k, float dt) {
    // Every change from the same v: a depends on k only.
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) {
        const float ki = k[i];
        glm::vec2 a(0.0f), aw(0.0f);
        for (std::uint32_t q = nf_start_[i]; q < nf_start_[i + 1]; ++q) a -= V0[nf_j_[q]] * (ki + k[nf_j_[q]]) * nf_g_[q];
        if (ki != 0.0f)
            for (std::uint32_t q = nb_start_[i]; q < nb_start_[i + 1]; ++q) aw -= gamma_ * ki * bV_[nb_b_[q]] * nb_g_[q];
        const float inv = dt / rest_density_[fluid[i]];
        v[i] += inv * (a + aw);
        dv_wall_[i] += inv * aw;
    }
}

void CpuDfsph::solve(bool divergence_solve, float dt) {
    const std::size_t n = x.size();
    std::vector<float>& k = divergence_solve ? kappa_v : kappa;
    for (float& ki : k) ki *= 0.5f;   // the warm start
    apply(k, dt);
    dk_.assign(n, 0.0f);
    for (int it = 0; it < cfg_.iterations; ++it) {
        for (std::size_t i = 0; i < n; ++i) {
            float d = divergence(i), total;
            if (divergence_solve) {
                if (theta[i] < theta_free_) d = std::min(d, 0.0f);
                total = std::max(k[i] + omega_ * d / (dt * D[i]), 0.0f);
            } else {
                const float e = theta[i] + dt * d - 1.0f;
                total = std::max(k[i] + omega_ * e / (dt * dt * D[i]), 0.0f);
            }
            dk_[i] = total - k[i];
        }
        for (std::size_t i = 0; i < n; ++i) k[i] += dk_[i];
        apply(dk_, dt);
    }
}

void CpuDfsph::clamp(glm::vec2& xi, glm::vec2& vi) const {
    for (const Obstacle& o : cfg_.obstacles) {
        glm::vec2 nrm;
        const float d = geometry::signed_distance(o, xi, &nrm);
        if (d < skin_) {
            xi += (skin_ - d) * nrm;
            stop_normal(vi, nrm);
        }
    }
    if (xi.x < skin_) { xi.x = skin_; vi.x = std::max(vi.x, 0.0f); }
    if (xi.x > domain_.x - skin_) { xi.x = domain_.x - skin_; vi.x = std::min(vi.x, 0.0f); }
    if (xi.y < skin_) { xi.y = skin_; vi.y = std::max(vi.y, 0.0f); }
    if (xi.y > domain_.y - skin_) { xi.y = domain_.y - skin_; vi.y = std::min(vi.y, 0.0f); }
}

void CpuDfsph::substep(float dt) {
    const std::size_t n = x.size();
    if (!valid_) lists();
    dv_wall_.assign(n, glm::vec2(0.0f));

    // Gravity and Morris et al. 1997's viscosity, from the substep's start.
    const glm::vec2 g = cfg_.gravity;
    if (viscous_) {
        scratch_v_ = v;
        for (std::size_t i = 0; i < n; ++i) {
            glm::vec2 a = g;
            const float mu_i = viscosity_[fluid[i]], rho_i = rest_density_[fluid[i]] * theta[i];
            for (std::uint32_t q = nf_start_[i]; q < nf_start_[i + 1]; ++q) {
                const std::uint32_t j = nf_j_[q];
                const float mu = mu_i + viscosity_[fluid[j]];
                if (mu <= 0.0f) continue;
                const glm::vec2 d = x[i] - x[j];
                const float rho_j = rest_density_[fluid[j]] * theta[j];
                a += m[j] * mu / (rho_i * rho_j) * glm::dot(d, nf_g_[q]) / (glm::dot(d, d) + eta2_) * (scratch_v_[i] - scratch_v_[j]);
            }
            v[i] += dt * a;
        }
    } else {
        for (glm::vec2& u : v) u += dt * g;
    }

    solve(false, dt);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] += dt * v[i];
        clamp(x[i], v[i]);
    }
    lists();
    solve(true, dt);

    // XSPH (Jacobi, from the solved velocities), then Coulomb friction against the boundary.
    scratch_v_ = v;
    const float c = cfg_.xsph, mu_f = cfg_.friction;
    for (std::size_t i = 0; i < n; ++i) {
        glm::vec2 sum(0.0f);
        for (std::uint32_t q = nf_start_[i]; q < nf_start_[i + 1]; ++q) {
            const std::uint32_t j = nf_j_[q];
            sum += V0[j] / theta[j] * nf_w_[q] * (scratch_v_[j] - scratch_v_[i]);
        }
        glm::vec2 vi = scratch_v_[i] + c * sum;
        const float dn = glm::length(dv_wall_[i]);
        if (mu_f > 0.0f && dn > 0.0f) {
            glm::vec2 vb(0.0f);
            float w = 0.0f;
            for (std::uint32_t q = nb_start_[i]; q < nb_start_[i + 1]; ++q) {
                const float wb = bV_[nb_b_[q]] * nb_w_[q];
                vb += wb * bv_[nb_b_[q]];
                w += wb;
            }
            if (w > 0.0f) vb /= w;
            const glm::vec2 nrm = dv_wall_[i] / dn, u = vi - vb, ut = u - glm::dot(u, nrm) * nrm;
            const float lt = glm::length(ut);
            if (lt > 0.0f) vi -= ut * (std::min(lt, mu_f * dn) / lt);
        }
        v[i] = vi;
    }
}

}  // namespace slosh::bench
