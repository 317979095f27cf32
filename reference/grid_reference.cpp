// CPU reference of the grid fluid: Stam, "Real-Time Fluid Dynamics for Games" (GDC 2003),
// with the boundary rule, solvers and step order of docs/kernels.md. Plain loops on purpose:
// this is what the GPU kernels are checked against, cell by cell.
#include "reference/grid_reference.hpp"
#include "reference/grid_mac.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/solid_mask.hpp"
#include "reference/grid_multigrid.hpp"

namespace slosh::reference {

template <class T>
Grid<T>::Grid(int w, int h_cells, T cell)
    : W(w), H(h_cells), h(cell), solid(std::size_t(w + 2) * std::size_t(h_cells + 2), 0) {
    for (int j = 0; j < H + 2; ++j)
        for (int i = 0; i < W + 2; ++i)
            if (i == 0 || j == 0 || i == W + 1 || j == H + 1) solid[idx(i, j)] = 1;
}

template <class T>
Grid<T>::Grid(const GridConfig& cfg)
    : W(cfg.width), H(cfg.height), h(T(cfg.h())), solid(geometry::solid_mask(cfg)) {}

// The value the schemes' interpolant reads at cell (i, j) (docs/kernels.md "Advection near
// solids"): its own at a fluid cell; at a solid one the boundary rule's ghost (ghosted() below,
// from the cell's side): the mean over its fluid edge neighbours of their values, the component
// normal to the shared face reflected; with none, the mean over its fluid diagonal neighbours,
// reflected across both faces; 0 with neither. A function of the cell alone, so the bilinear
// interpolant over these values is continuous.
template <class T>
T ghost_value(const Grid<T>& g, PlaneKind kind, const Plane<T>& x, int i, int j) {
    if (!g.is_solid(i, j)) return x[std::size_t(g.idx(i, j))];
    auto fluid = [&](int a, int b) { return a >= 0 && b >= 0 && a <= g.W + 1 && b <= g.H + 1 && !g.is_solid(a, b); };
    auto value = [&](int a, int b) { return x[std::size_t(g.idx(a, b))]; };
    return ghost_mean(i, j, kind == PlaneKind::U ? T(-1) : T(1), kind == PlaneKind::V ? T(-1) : T(1), fluid, value);
}

namespace {

// docs/kernels.md "Boundary rule": what a stencil centred on fluid cell c reads for its
// neighbour n. A solid neighbour gives a ghost built from x_c (Stam's set_bnd, per
// neighbour): +x_c for scalars, and -x_c for the velocity component normal to that wall.
template <class T>
T ghosted(const Grid<T>& g, PlaneKind kind, const Plane<T>& x, int c, int n, bool horizontal) {
    if (!g.solid[n]) return x[n];
    const bool normal = (kind == PlaneKind::U && horizontal) || (kind == PlaneKind::V && !horizontal);
    return normal ? -x[c] : x[c];
}

template <class T>
T east(const Grid<T>& g, PlaneKind k, const Plane<T>& x, int c) { return ghosted(g, k, x, c, c + 1, true); }
template <class T>
T west(const Grid<T>& g, PlaneKind k, const Plane<T>& x, int c) { return ghosted(g, k, x, c, c - 1, true); }
template <class T>
T north(const Grid<T>& g, PlaneKind k, const Plane<T>& x, int c) { return ghosted(g, k, x, c, c + g.stride(), false); }
template <class T>
T south(const Grid<T>& g, PlaneKind k, const Plane<T>& x, int c) { return ghosted(g, k, x, c, c - g.stride(), false); }

template <class T>
T neighbour_sum(const Grid<T>& g, PlaneKind k, const Plane<T>& x, int c) {
    return east(g, k, x, c) + west(g, k, x, c) + north(g, k, x, c) + south(g, k, x, c);
}

// Relaxes x_c = (b_c + a·Σ x̃_n) / denom on the fluid cells, starting from the x given
// (Stam's lin_solve, shared by diffuse and project). Jacobi reads only the previous
// iterate; red-black Gauss-Seidel updates in place, cells with i+j even first.
template <class T>
void lin_solve(const Grid<T>& g, PlaneKind kind, Plane<T>& x, const Plane<T>& b, T a, T denom,
               int iterations, Solver solver) {
    if (solver == Solver::Jacobi) {
        Plane<T> next = x;
        for (int k = 0; k < iterations; ++k) {
            for (int j = 1; j <= g.H; ++j)
                for (int i = 1; i <= g.W; ++i) {
                    const int c = g.idx(i, j);
                    if (!g.solid[c]) next[c] = (b[c] + a * neighbour_sum(g, kind, x, c)) / denom;
                }
            std::swap(x, next);
        }
        return;
    }
    for (int k = 0; k < iterations; ++k)
        for (int parity = 0; parity < 2; ++parity)
            for (int j = 1; j <= g.H; ++j)
                for (int i = 1; i <= g.W; ++i) {
                    const int c = g.idx(i, j);
                    if ((i + j) % 2 == parity && !g.solid[c])
                        x[c] = (b[c] + a * neighbour_sum(g, kind, x, c)) / denom;
                }
}

}  // namespace

template <class T>
void add_source(const Grid<T>& g, Plane<T>& x, glm::dvec2 pos, T radius, T amount) {
    const T px = T(pos.x), py = T(pos.y), r2 = radius * radius, cutoff2 = 9 * r2;   // d <= 3r
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            const T dx = (T(i) - T(0.5)) * g.h - px, dy = (T(j) - T(0.5)) * g.h - py;
            const T d2 = dx * dx + dy * dy;
            if (!g.solid[c] && d2 <= cutoff2) x[c] += std::exp(-d2 / r2) * amount;
        }
}

template <class T>
void diffuse(const Grid<T>& g, PlaneKind kind, Plane<T>& x, const Plane<T>& x0, T a,
             int iterations, Solver solver) {
    x = x0;   // the initial iterate, and the result when a = 0
    if (a == 0) return;
    lin_solve(g, kind, x, x0, a, 1 + 4 * a, iterations, solver);
}

template <class T>
void advect(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u,
            const Plane<T>& v, T dt) {
    dst.assign(std::size_t(g.cells()), T(0));
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            if (g.solid[c]) continue;
            // Trace back in cell units, clamped to the interior's outer cell centres ± 0.5.
            const T x = std::clamp(T(i) - dt * u[c] / g.h, T(0.5), T(g.W) + T(0.5));
            const T y = std::clamp(T(j) - dt * v[c] / g.h, T(0.5), T(g.H) + T(0.5));
            const int i0 = int(std::floor(x)), j0 = int(std::floor(y));
            const T s = x - T(i0), t = y - T(j0);
            // Bilinear taps; solid ones are dropped and the fluid weights renormalised.
            T value = 0, weight = 0;
            auto tap = [&](int ti, int tj, T w) {
                const int n = g.idx(ti, tj);
                if (g.solid[n]) return;
                value += w * src[n];
                weight += w;
            };
            tap(i0, j0, (1 - s) * (1 - t));
            tap(i0 + 1, j0, s * (1 - t));
            tap(i0, j0 + 1, (1 - s) * t);
            tap(i0 + 1, j0 + 1, s * t);
            dst[c] = weight < T(1e-6) ? src[c] : value / weight;
        }
}


namespace {

// docs/kernels.md "Monotone cubic": the limited slope at a node from the differences on its
// left and right (0 at a local extremum, at most 3x either difference: Fritsch & Carlson's
// sufficient box 0 <= alpha, beta <= 3, so the Hermite piece stays within its two nodes).
template <class T>
T limited_slope(T left, T right) {
    if (!(left * right > 0)) return T(0);
    const T m = std::min({std::abs(left + right) / 2, 3 * std::abs(left), 3 * std::abs(right)});
    return right > 0 ? m : -m;
}

// The cubic Hermite piece between f1 (t = 0) and f2 (t = 1), slopes from f0 and f3.
template <class T>
T hermite(T f0, T f1, T f2, T f3, T t) {
    const T m1 = limited_slope(f1 - f0, f2 - f1), m2 = limited_slope(f2 - f1, f3 - f2);
    const T t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * f1 + (t3 - 2 * t2 + t) * m1 + (3 * t2 - 2 * t3) * f2 + (t3 - t2) * m2;
}

template <class T>
T sample_or(const Grid<T>& g, const Plane<T>& src, std::pair<T, T> p, Interpolation interpolation, T fallback);

// The point a trace from cell (i, j) reaches, in cell units, clamped as Stam's advect is:
// sign -1 traces back (the semi-Lagrangian step), +1 forward (Selle et al.'s reverse step).
// Euler: one step with the cell's velocity. RK2 (midpoint): the velocity sampled (bilinear
// over the fluid taps; the cell's own where none is fluid) at the clamped half step.
template <class T>
std::pair<T, T> trace(const Grid<T>& g, int i, int j, const Plane<T>& u, const Plane<T>& v, T dt, T sign,
                      Backtrace backtrace) {
    const int c = g.idx(i, j);
    auto clamped = [&](T x, T y) {
        return std::pair<T, T>{std::clamp(x, T(0.5), T(g.W) + T(0.5)), std::clamp(y, T(0.5), T(g.H) + T(0.5))};
    };
    T vx = u[c], vy = v[c];
    if (backtrace == Backtrace::Rk2) {
        const auto mid = clamped(T(i) + sign * dt * vx / (2 * g.h), T(j) + sign * dt * vy / (2 * g.h));
        vx = sample_or(g, u, mid, Interpolation::Linear, u[c]);
        vy = sample_or(g, v, mid, Interpolation::Linear, v[c]);
    }
    return clamped(T(i) + sign * dt * vx / g.h, T(j) + sign * dt * vy / g.h);
}

// The four bilinear taps around p = (x, y) (00, 10, 01, 11), solid ones holding their ghost;
// `any` is false when no tap is fluid.
template <class T>
struct GhostTaps {
    T value[4];
    T s, t;
    bool any;
};

template <class T>
GhostTaps<T> ghost_taps(const Grid<T>& g, PlaneKind kind, const Plane<T>& x, std::pair<T, T> p) {
    const int i0 = int(std::floor(p.first)), j0 = int(std::floor(p.second));
    GhostTaps<T> r{{}, p.first - T(i0), p.second - T(j0), false};
    for (int k = 0; k < 4; ++k) {
        const int i = i0 + (k & 1), j = j0 + (k >> 1);
        r.value[k] = ghost_value(g, kind, x, i, j);
        r.any = r.any || !g.is_solid(i, j);
    }
    return r;
}

// True when a tap around p is fluid; lo and hi get the limiter's range: the extrema of the
// fluid taps for a scalar (a dye gets no value its neighbourhood does not hold), of the
// ghost-filled taps for a velocity component (the reflected normal component bounds the flow
// towards a wall).
template <class T>
bool tap_range(const Grid<T>& g, PlaneKind kind, const Plane<T>& x, std::pair<T, T> p, T& lo, T& hi) {
    const GhostTaps<T> t = ghost_taps(g, kind, x, p);
    const int i0 = int(std::floor(p.first)), j0 = int(std::floor(p.second));
    lo = T(INFINITY);
    hi = T(-INFINITY);
    for (int k = 0; k < 4; ++k) {
        if (kind == PlaneKind::Scalar && g.is_solid(i0 + (k & 1), j0 + (k >> 1))) continue;
        lo = std::min(lo, t.value[k]);
        hi = std::max(hi, t.value[k]);
    }
    return t.any;
}

// Whether the monotone cubic's 4x4 taps around (i0, j0) (i0 - 1 .. i0 + 2, the same for j) lie in
// the array and are all fluid.
template <class T>
bool cubic_fluid(const Grid<T>& g, int i0, int j0) {
    if (!(i0 >= 1 && j0 >= 1 && i0 + 2 <= g.W + 1 && j0 + 2 <= g.H + 1)) return false;
    for (int dj = -1; dj <= 2; ++dj)
        for (int di = -1; di <= 2; ++di)
            if (g.is_solid(i0 + di, j0 + dj)) return false;
    return true;
}

template <class T>
T sample_or(const Grid<T>& g, const Plane<T>& src, std::pair<T, T> p, Interpolation interpolation, T fallback) {
    const T x = p.first, y = p.second;
    const int i0 = int(std::floor(x)), j0 = int(std::floor(y));
    const T s = x - T(i0), t = y - T(j0);
    if (interpolation == Interpolation::MonotoneCubic && cubic_fluid(g, i0, j0)) {
        T row[4];
        for (int k = 0; k < 4; ++k) {
            auto at = [&](int di) { return src[std::size_t(g.idx(i0 + di, j0 - 1 + k))]; };
            row[k] = hermite(at(-1), at(0), at(1), at(2), s);
        }
        return hermite(row[0], row[1], row[2], row[3], t);
    }
    // Bilinear over the fluid taps, renormalised (Stam's advect with the solid rule).
    T value = 0, weight = 0;
    auto tap = [&](int ti, int tj, T w) {
        if (g.is_solid(ti, tj)) return;
        value += w * src[std::size_t(g.idx(ti, tj))];
        weight += w;
    };
    tap(i0, j0, (1 - s) * (1 - t));
    tap(i0 + 1, j0, s * (1 - t));
    tap(i0, j0 + 1, (1 - s) * t);
    tap(i0 + 1, j0 + 1, s * t);
    return weight < T(1e-6) ? fallback : value / weight;
}

// The schemes' interpolant (advect with an AdvectScheme): monotone cubic where its 4x4 taps
// are fluid, else bilinear over the ghost-filled taps; `fallback` where no tap is fluid.
template <class T>
T sample_ghosted(const Grid<T>& g, PlaneKind kind, const Plane<T>& src, std::pair<T, T> p, Interpolation interpolation,
                 T fallback) {
    if (interpolation == Interpolation::MonotoneCubic &&
        cubic_fluid(g, int(std::floor(p.first)), int(std::floor(p.second))))
        return sample_or(g, src, p, interpolation, fallback);
    const GhostTaps<T> t = ghost_taps(g, kind, src, p);
    if (!t.any) return fallback;
    return (1 - t.s) * (1 - t.t) * t.value[0] + t.s * (1 - t.t) * t.value[1] + (1 - t.s) * t.t * t.value[2] +
           t.s * t.t * t.value[3];
}

}  // namespace

template <class T>
T sample(const Grid<T>& g, const Plane<T>& src, T x, T y, Interpolation interpolation) {
    return sample_or(g, src, {x, y}, interpolation, T(0));
}

template <class T>
T monotone_hermite(T f0, T f1, T f2, T f3, T t) {
    return hermite(f0, f1, f2, f3, t);
}

template <class T>
void advect(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u,
            const Plane<T>& v, T dt, const AdvectScheme& scheme, PlaneKind kind) {
    if (scheme.advection == Advection::SemiLagrangian && scheme.interpolation == Interpolation::Linear &&
        scheme.backtrace == Backtrace::Euler) {
        advect(g, dst, src, u, v, dt);
        return;
    }
    const Interpolation I = scheme.interpolation;
    const auto n = std::size_t(g.cells());
    auto at = [&](const Plane<T>& x, std::pair<T, T> p, T fallback) { return sample_ghosted(g, kind, x, p, I, fallback); };
    // A: the forward semi-Lagrangian step with the chosen interpolant.
    Plane<T> ahead(n, T(0));
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!g.solid[c]) ahead[c] = at(src, trace(g, i, j, u, v, dt, T(-1), scheme.backtrace), src[c]);
        }
    if (scheme.advection == Advection::SemiLagrangian) {
        dst = std::move(ahead);
        return;
    }
    dst.assign(n, T(0));
    T lo, hi, lo2, hi2;
    if (scheme.advection == Advection::MacCormack) {
        // phi = A(phi_n) + (phi_n - A^R(A(phi_n))) / 2, clamped to phi_n's (ghost-filled) taps at
        // the back trace; the plain A(phi_n) where either trace has no fluid tap.
        for (int j = 1; j <= g.H; ++j)
            for (int i = 1; i <= g.W; ++i) {
                const auto c = std::size_t(g.idx(i, j));
                if (g.solid[c]) continue;
                const auto back = trace(g, i, j, u, v, dt, T(-1), scheme.backtrace), fwd = trace(g, i, j, u, v, dt, T(1), scheme.backtrace);
                if (!tap_range(g, kind, src, back, lo, hi) || !tap_range(g, kind, ahead, fwd, lo2, hi2)) {
                    dst[c] = ahead[c];
                    continue;
                }
                const T corrected = ahead[c] + (src[c] - at(ahead, fwd, ahead[c])) / 2;
                dst[c] = std::clamp(corrected, lo, hi);
            }
        return;
    }
    // BFECC: phi~ = phi_n + (phi_n - A^R(A(phi_n))) / 2 (phi_n where the reverse trace has no
    // fluid tap), then A(phi~) clamped to phi_n's taps; A(phi_n) where the back trace has none.
    Plane<T> mid(n, T(0));
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (g.solid[c]) continue;
            const auto fwd = trace(g, i, j, u, v, dt, T(1), scheme.backtrace);
            mid[c] = tap_range(g, kind, ahead, fwd, lo2, hi2) ? src[c] + (src[c] - at(ahead, fwd, ahead[c])) / 2 : src[c];
        }
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (g.solid[c]) continue;
            const auto back = trace(g, i, j, u, v, dt, T(-1), scheme.backtrace);
            dst[c] = tap_range(g, kind, src, back, lo, hi) ? std::clamp(at(mid, back, mid[c]), lo, hi) : ahead[c];
        }
}

template <class T>
void conserve_total(const Grid<T>& g, Plane<T>& x, T total) {
    const T now = fluid_sum(g, x);
    if (!(now > 0 && total > 0)) return;
    const T ratio = total / now;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[std::size_t(c)]) x[std::size_t(c)] *= ratio;
}

template <class T>
void divergence(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, Plane<T>& div) {
    using K = PlaneKind;
    div.assign(std::size_t(g.cells()), T(0));
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            if (g.solid[c]) continue;
            div[c] = (east(g, K::U, u, c) - west(g, K::U, u, c) + north(g, K::V, v, c) -
                      south(g, K::V, v, c)) / (2 * g.h);
        }
}

template <class T>
void pressure_solve(const Grid<T>& g, const Plane<T>& div, Plane<T>& p, int iterations,
                    Solver solver, bool warm) {
    // ∇²p = div: p_c = (Σ p̃_n − h²·div_c) / 4, from p = 0 (or the given p when warm).
    Plane<T> rhs(std::size_t(g.cells()), T(0));
    for (int c = 0; c < g.cells(); ++c) rhs[c] = -(g.h * g.h * div[c]);
    if (!warm || p.size() != std::size_t(g.cells())) p.assign(std::size_t(g.cells()), T(0));
    if (solver == Solver::Multigrid) {   // `iterations` V-cycles, in double
        Grid<double> gd(g.W, g.H, double(g.h));
        gd.solid = g.solid;
        Plane<double> pd(p.begin(), p.end()), dd(div.begin(), div.end());
        MultigridReference(gd).solve(pd, dd, iterations);
        for (std::size_t c = 0; c < p.size(); ++c) p[c] = T(pd[c]);
        return;
    }
    lin_solve(g, PlaneKind::Scalar, p, rhs, T(1), T(4), iterations, solver);
}

template <class T>
double pressure_residual_ratio(const Grid<T>& g, const Plane<T>& p, const Plane<T>& div) {
    double rr = 0, bb = 0;
    const double h2 = double(g.h) * double(g.h);
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            if (g.solid[c]) continue;
            const double lap = (double(neighbour_sum(g, PlaneKind::Scalar, p, c)) - 4.0 * double(p[c])) / h2;
            const double r = double(div[c]) - lap;
            rr += r * r;
            bb += double(div[c]) * double(div[c]);
        }
    return bb > 0 ? std::sqrt(rr / bb) : 0.0;
}

template <class T>
int pressure_solve_to_tolerance(const Grid<T>& g, const Plane<T>& div, Plane<T>& p, int cap, Solver solver,
                                double tolerance, bool warm) {
    const int every = solver == Solver::Multigrid ? 1 : kPressureCheckSweeps;
    int done = 0;
    while (done < cap) {
        const int n = std::min(every, cap - done);
        pressure_solve(g, div, p, n, solver, warm || done > 0);
        done += n;
        if (done < cap && pressure_residual_ratio(g, p, div) <= tolerance) break;
    }
    return done;
}

template <class T>
void subtract_gradient(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& p) {
    using K = PlaneKind;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const int c = g.idx(i, j);
            if (g.solid[c]) continue;
            u[c] -= (east(g, K::Scalar, p, c) - west(g, K::Scalar, p, c)) / (2 * g.h);
            v[c] -= (north(g, K::Scalar, p, c) - south(g, K::Scalar, p, c)) / (2 * g.h);
        }
}

template <class T>
void project(const Grid<T>& g, Plane<T>& u, Plane<T>& v, int iterations, Solver solver,
             Plane<T>* warm) {
    Plane<T> div, cold;
    Plane<T>& p = warm ? *warm : cold;
    divergence(g, u, v, div);
    pressure_solve(g, div, p, iterations, solver, warm != nullptr);
    subtract_gradient(g, u, v, p);
}

template <class T>
void vel_step(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T viscosity, T dt,
              int diffusion_iterations, int pressure_iterations, Solver solver,
              Plane<T>* warm_first, Plane<T>* warm_second, const AdvectScheme& scheme, VelocityStep step) {
    const T a = viscosity * dt / (g.h * g.h);
    if (a != 0) {
        const Plane<T> u0 = u, v0 = v;
        diffuse(g, PlaneKind::U, u, u0, a, diffusion_iterations, solver);
        diffuse(g, PlaneKind::V, v, v0, a, diffusion_iterations, solver);
    }
    if (step == VelocityStep::Reflection) {
        const Plane<T> u0 = u, v0 = v;
        advect(g, u, u0, u0, v0, dt / 2, scheme, PlaneKind::U);
        advect(g, v, v0, u0, v0, dt / 2, scheme, PlaneKind::V);
        const Plane<T> uh = u, vh = v;   // u_{1/2}
        project(g, u, v, pressure_iterations, solver, warm_first);
        const Plane<T> up = u, vp = v;   // its projection, the tracer of the second half
        Plane<T> ur(u.size()), vr(v.size());
        for (std::size_t c = 0; c < u.size(); ++c) {
            ur[c] = 2 * up[c] - uh[c];
            vr[c] = 2 * vp[c] - vh[c];
        }
        advect(g, u, ur, up, vp, dt / 2, scheme, PlaneKind::U);
        advect(g, v, vr, up, vp, dt / 2, scheme, PlaneKind::V);
        project(g, u, v, pressure_iterations, solver, warm_second);
        return;
    }
    project(g, u, v, pressure_iterations, solver, warm_first);
    const Plane<T> u0 = u, v0 = v;   // both components traced with the old velocity
    advect(g, u, u0, u0, v0, dt, scheme, PlaneKind::U);
    advect(g, v, v0, u0, v0, dt, scheme, PlaneKind::V);
    project(g, u, v, pressure_iterations, solver, warm_second);
}

template <class T>
void dens_step(const Grid<T>& g, Plane<T>& x, const Plane<T>& u, const Plane<T>& v,
               T diffusion, T dt, int diffusion_iterations, Solver solver, bool moving,
               const AdvectScheme& scheme, bool conserve) {
    const T a = diffusion * dt / (g.h * g.h);
    if (a != 0) {
        const Plane<T> x0 = x;
        diffuse(g, PlaneKind::Scalar, x, x0, a, diffusion_iterations, solver);
    }
    if (moving) {
        const Plane<T> x0 = x;
        advect(g, x, x0, u, v, dt, scheme);
        if (conserve) conserve_total(g, x, fluid_sum(g, x0));
    }
}

template <class T>
GridSolver<T>::GridSolver(const GridConfig& cfg, T dt)
    : cfg_(cfg), g_(cfg), moving_(cfg.has_velocity()), dt_(dt),
      splat_done_(cfg.splats.size(), false) {
    u.assign(std::size_t(g_.cells()), T(0));
    v.assign(std::size_t(g_.cells()), T(0));
    dye.assign(cfg.layers.size(), Plane<T>(std::size_t(g_.cells()), T(0)));
}

template <class T>
void GridSolver<T>::add_sources(glm::vec2 pos, float radius, int layer, T amount,
                                glm::dvec2 velocity) {
    if (layer >= 0) add_source(g_, dye[std::size_t(layer)], glm::dvec2(pos), T(radius), amount);
    if (moving_ && cfg_.layout == GridLayout::Mac) {
        mac_add_velocity_source(g_, u, v, glm::dvec2(pos), T(radius), velocity);
    } else if (moving_) {
        add_source(g_, u, glm::dvec2(pos), T(radius), T(velocity.x));
        add_source(g_, v, glm::dvec2(pos), T(radius), T(velocity.y));
    }
}

template <class T>
void GridSolver<T>::step() {
    // 1. Sources: splats now due (once each), emitters active at t (start <= t < stop).
    for (std::size_t k = 0; k < cfg_.splats.size(); ++k) {
        const Splat& s = cfg_.splats[k];
        if (splat_done_[k] || T(s.time) > t_) continue;
        add_sources(s.position, s.radius, s.layer, T(s.amount), glm::dvec2(s.velocity));
        splat_done_[k] = true;
    }
    for (const Emitter& e : cfg_.emitters) {
        if (!(T(e.start) <= t_ && t_ < T(e.stop))) continue;
        add_sources(e.position, e.radius, e.layer, T(e.rate) * dt_,
                    glm::dvec2(T(e.force.x) * dt_, T(e.force.y) * dt_));
    }
    // 2. Velocity step, only when the scene can move fluid.
    const bool mac = cfg_.layout == GridLayout::Mac;
    if (moving_) {
        Plane<T>* warm_first = cfg_.pressure_warm_start ? &pressure[0] : nullptr;
        Plane<T>* warm_second = cfg_.pressure_warm_start ? &pressure[1] : nullptr;
        const AdvectScheme scheme{cfg_.advection_of_velocity(), cfg_.interpolation, cfg_.backtrace};
        if (mac)
            mac_vel_step<T>(g_, u, v, T(cfg_.viscosity), dt_, cfg_.diffusion_sweeps(cfg_.viscosity, double(dt_)), cfg_.pressure_iterations,
                            cfg_.solver, warm_first, warm_second, scheme, cfg_.pressure_refinements, cfg_.velocity_step);
        else
            vel_step<T>(g_, u, v, T(cfg_.viscosity), dt_, cfg_.diffusion_sweeps(cfg_.viscosity, double(dt_)), cfg_.pressure_iterations,
                        cfg_.solver, warm_first, warm_second, scheme, cfg_.velocity_step);
    }
    // 3. Density step per layer, advected by the new velocity with the layer's own scheme and
    //    interpolant (grid.layers[i].advection, .interpolation; the grid's when unset); every
    //    layer diffused with the sweeps of the engine's one dye pass.
    const int dye_sweeps = cfg_.dye_diffusion_sweeps(double(dt_));
    for (std::size_t l = 0; l < dye.size(); ++l)
        (mac ? mac_dens_step<T> : dens_step<T>)(g_, dye[l], u, v, T(cfg_.layers[l].diffusion), dt_, dye_sweeps,
                  cfg_.solver, moving_, AdvectScheme{cfg_.advection_of_layer(l), cfg_.interpolation_of_layer(l), cfg_.backtrace},
                  cfg_.layers[l].conserve);
    ++steps_;
    t_ = T(steps_) * dt_;
}

template <class T>
T fluid_norm(const Grid<T>& g, const Plane<T>& x) {
    T sum = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[c]) sum += x[c] * x[c];
    return std::sqrt(sum);
}

template <class T>
T fluid_sum(const Grid<T>& g, const Plane<T>& x) {
    T sum = 0;
    for (int c = 0; c < g.cells(); ++c)
        if (!g.solid[c]) sum += x[c];
    return sum;
}

#define SLOSH_REFERENCE_INSTANTIATE(T)                                                        \
    template struct Grid<T>;                                                                  \
    template class GridSolver<T>;                                                             \
    template void add_source<T>(const Grid<T>&, Plane<T>&, glm::dvec2, T, T);                 \
    template void diffuse<T>(const Grid<T>&, PlaneKind, Plane<T>&, const Plane<T>&, T, int,    \
                             Solver);                                                         \
    template void advect<T>(const Grid<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&,       \
                            const Plane<T>&, T);                                              \
    template void advect<T>(const Grid<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&,       \
                            const Plane<T>&, T, const AdvectScheme&, PlaneKind);                         \
    template T sample<T>(const Grid<T>&, const Plane<T>&, T, T, Interpolation);               \
    template T ghost_value<T>(const Grid<T>&, PlaneKind, const Plane<T>&, int, int);           \
    template T monotone_hermite<T>(T, T, T, T, T);                                            \
    template void conserve_total<T>(const Grid<T>&, Plane<T>&, T);                            \
    template void divergence<T>(const Grid<T>&, const Plane<T>&, const Plane<T>&, Plane<T>&);  \
    template void pressure_solve<T>(const Grid<T>&, const Plane<T>&, Plane<T>&, int, Solver, bool);  \
    template double pressure_residual_ratio<T>(const Grid<T>&, const Plane<T>&, const Plane<T>&);   \
    template int pressure_solve_to_tolerance<T>(const Grid<T>&, const Plane<T>&, Plane<T>&, int, Solver, double, bool); \
    template void subtract_gradient<T>(const Grid<T>&, Plane<T>&, Plane<T>&, const Plane<T>&); \
    template void project<T>(const Grid<T>&, Plane<T>&, Plane<T>&, int, Solver, Plane<T>*);               \
    template void vel_step<T>(const Grid<T>&, Plane<T>&, Plane<T>&, T, T, int, int, Solver, Plane<T>*, Plane<T>*,   \
                              const AdvectScheme&, VelocityStep);                                         \
    template void dens_step<T>(const Grid<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&, T, \
                               T, int, Solver, bool, const AdvectScheme&, bool);              \
    template T fluid_norm<T>(const Grid<T>&, const Plane<T>&);                                \
    template T fluid_sum<T>(const Grid<T>&, const Plane<T>&);

SLOSH_REFERENCE_INSTANTIATE(float)
SLOSH_REFERENCE_INSTANTIATE(double)

#undef SLOSH_REFERENCE_INSTANTIATE

}  // namespace slosh::reference
