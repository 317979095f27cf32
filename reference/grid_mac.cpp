// CPU reference of the staggered (MAC) layout (docs/kernels.md "MAC layout"). Plain loops on
// purpose: the GPU kernels (kernels/mac_*.comp, diffuse.comp with face flags) are checked
// against these face by face.
#include "reference/grid_mac.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace slosh::reference {

template <class T>
bool mac_face_solid(const Grid<T>& g, int axis, int i, int j) {
    const int i2 = axis == 0 ? i + 1 : i, j2 = axis == 0 ? j : j + 1;
    if (i < 0 || j < 0 || i2 > g.W + 1 || j2 > g.H + 1) return true;
    return g.is_solid(i, j) || g.is_solid(i2, j2);
}

template <class T>
void mac_zero_solid_faces(const Grid<T>& g, Plane<T>& u, Plane<T>& v) {
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            if (mac_face_solid(g, 0, i, j)) u[std::size_t(g.idx(i, j))] = T(0);
            if (mac_face_solid(g, 1, i, j)) v[std::size_t(g.idx(i, j))] = T(0);
        }
}

template <class T>
void mac_divergence(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, Plane<T>& div) {
    div.assign(std::size_t(g.cells()), T(0));
    // A solid face's normal velocity is 0 whatever is stored.
    auto U = [&](int i, int j) { return mac_face_solid(g, 0, i, j) ? T(0) : u[std::size_t(g.idx(i, j))]; };
    auto V = [&](int i, int j) { return mac_face_solid(g, 1, i, j) ? T(0) : v[std::size_t(g.idx(i, j))]; };
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            if (!g.is_solid(i, j)) div[std::size_t(g.idx(i, j))] = (U(i, j) - U(i - 1, j) + V(i, j) - V(i, j - 1)) / g.h;
}

template <class T>
void mac_subtract_gradient(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& p) {
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!mac_face_solid(g, 0, i, j)) u[c] -= (p[std::size_t(g.idx(i + 1, j))] - p[c]) / g.h;
            if (!mac_face_solid(g, 1, i, j)) v[c] -= (p[std::size_t(g.idx(i, j + 1))] - p[c]) / g.h;
        }
}

template <class T>
void mac_project(const Grid<T>& g, Plane<T>& u, Plane<T>& v, int iterations, Solver solver, Plane<T>* warm,
                 int rounds) {
    Plane<T> div, cold;
    Plane<T>& p = warm ? *warm : cold;
    mac_divergence(g, u, v, div);
    pressure_solve(g, div, p, iterations, solver, warm != nullptr);
    mac_subtract_gradient(g, u, v, p);
    for (int r = 1; r < rounds; ++r) {
        Plane<T> e;
        mac_divergence(g, u, v, div);
        pressure_solve(g, div, e, iterations, solver, false);
        mac_subtract_gradient(g, u, v, e);
        for (int j = 1; j <= g.H; ++j)
            for (int i = 1; i <= g.W; ++i)
                if (!g.is_solid(i, j)) p[std::size_t(g.idx(i, j))] += e[std::size_t(g.idx(i, j))];
    }
}

template <class T>
void mac_diffuse(const Grid<T>& g, int axis, Plane<T>& x, const Plane<T>& x0, T a, int iterations, Solver solver) {
    x = x0;
    if (a == 0) return;
    // The new value of fluid face (i, j) from the iterate `from`.
    auto relax = [&](const Plane<T>& from, int i, int j) {
        const T xc = from[std::size_t(g.idx(i, j))];
        auto normal = [&](int ti, int tj) { return from[std::size_t(g.idx(ti, tj))]; };
        auto tangential = [&](int ti, int tj) {
            return mac_face_solid(g, axis, ti, tj) ? xc : from[std::size_t(g.idx(ti, tj))];
        };
        const T sum = axis == 0 ? normal(i - 1, j) + normal(i + 1, j) + tangential(i, j - 1) + tangential(i, j + 1)
                                : tangential(i - 1, j) + tangential(i + 1, j) + normal(i, j - 1) + normal(i, j + 1);
        return (x0[std::size_t(g.idx(i, j))] + a * sum) / (1 + 4 * a);
    };
    if (solver == Solver::Jacobi) {
        Plane<T> next = x;
        for (int k = 0; k < iterations; ++k) {
            for (int j = 1; j <= g.H; ++j)
                for (int i = 1; i <= g.W; ++i)
                    if (!mac_face_solid(g, axis, i, j)) next[std::size_t(g.idx(i, j))] = relax(x, i, j);
            std::swap(x, next);
        }
        return;
    }
    for (int k = 0; k < iterations; ++k)
        for (int parity = 0; parity < 2; ++parity)
            for (int j = 1; j <= g.H; ++j)
                for (int i = 1; i <= g.W; ++i)
                    if ((i + j) % 2 == parity && !mac_face_solid(g, axis, i, j))
                        x[std::size_t(g.idx(i, j))] = relax(x, i, j);
}

namespace {

// The bilinear taps a point reads: lower-left (i0, j0), weights (dropped taps 0), and whether
// all four are fluid; and whether the monotone cubic's 4x4 taps (i0 - 1 .. i0 + 2, the same
// for j) are all kept, with the fraction (s, r) past (i0, j0) it reads.
template <class T>
struct Taps {
    int i0 = 0, j0 = 0;
    T s = 0, r = 0;
    T w[4] = {0, 0, 0, 0};   // (i0, j0), (i0+1, j0), (i0, j0+1), (i0+1, j0+1)
    T wsum = 0;
    bool cubic = false;
    int axis = -1;       // the plane sampled: 0 u faces, 1 v faces, -1 cells
    bool dropped[4] = {false, false, false, false};   // a face inside the solids, or a solid cell
    bool any = false;    // a tap is kept
};

// The value the schemes' interpolant reads at a dropped tap (docs/kernels.md "Advection near
// solids"), as grid_reference.cpp's ghost_value for a cell: the mean over its kept edge
// neighbours on the same lattice, a neighbour along the plane's own axis reflected (the normal
// component across a solid face) and one across it copied; with none, the kept diagonal
// neighbours, reflected; 0 with neither. Cells (axis -1): a scalar's ghost, copied.
template <class T>
T ghost_tap(const Grid<T>& g, const Plane<T>& x, int axis, int i, int j) {
    if (axis < 0) return ghost_value(g, PlaneKind::Scalar, x, i, j);
    auto kept = [&](int a, int b) {
        const int a2 = axis == 0 ? a + 1 : a, b2 = axis == 0 ? b : b + 1;
        if (a < 0 || b < 0 || a2 > g.W + 1 || b2 > g.H + 1) return false;
        return !(g.is_solid(a, b) && g.is_solid(a2, b2));
    };
    auto value = [&](int a, int b) { return x[std::size_t(g.idx(a, b))]; };
    return ghost_mean(i, j, axis == 0 ? T(-1) : T(1), axis == 1 ? T(-1) : T(1), kept, value);
}

// Whether the 4x4 around (i0, j0) lies in the lattice [lo, hi_i] x [lo, hi_j] and `dropped`
// drops none of its taps.
template <class Dropped>
bool cubic_taps(int i0, int j0, int lo, int hi_i, int hi_j, Dropped dropped) {
    if (i0 - 1 < lo || j0 - 1 < lo || i0 + 2 > hi_i || j0 + 2 > hi_j) return false;
    for (int j = j0 - 1; j <= j0 + 2; ++j)
        for (int i = i0 - 1; i <= i0 + 2; ++i)
            if (dropped(i, j)) return false;
    return true;
}

// Face plane `axis` at the point (x, y) in cell units; `cubic`: the 4x4 on the faces
// [0, W] x [0, H] when no tap is inside the solids (never for the tracing velocity).
template <class T>
Taps<T> face_taps(const Grid<T>& g, int axis, T x, T y, bool cubic = false) {
    T qx = x - (axis == 0 ? T(0.5) : T(0)), qy = y - (axis == 1 ? T(0.5) : T(0));
    qx = std::clamp(qx, axis == 0 ? T(0) : T(1), T(g.W));
    qy = std::clamp(qy, axis == 1 ? T(0) : T(1), T(g.H));
    Taps<T> t;
    t.i0 = std::min(int(std::floor(qx)), g.W - 1);
    t.j0 = std::min(int(std::floor(qy)), g.H - 1);
    const T s = qx - T(t.i0), r = qy - T(t.j0);
    t.s = s;
    t.r = r;
    const T w[4] = {(1 - s) * (1 - r), s * (1 - r), (1 - s) * r, s * r};
    auto inside = [&](int i, int j) {
        const int i2 = axis == 0 ? i + 1 : i, j2 = axis == 0 ? j : j + 1;
        return g.is_solid(i, j) && g.is_solid(i2, j2);
    };
    t.axis = axis;
    for (int k = 0; k < 4; ++k) {
        const int i = t.i0 + (k & 1), j = t.j0 + (k >> 1);
        t.dropped[k] = inside(i, j);
        t.w[k] = t.dropped[k] ? T(0) : w[k];
        t.wsum += t.w[k];
        t.any = t.any || !t.dropped[k];
    }
    t.cubic = cubic && cubic_taps(t.i0, t.j0, 0, g.W, g.H, inside);
    return t;
}

// A cell-centred plane at (x, y), already in [0.5, W + 0.5] x [0.5, H + 0.5]: solid cells
// dropped; `cubic`: the 4x4 on the cells [0, W + 1] x [0, H + 1] when all 16 are fluid.
template <class T>
Taps<T> cell_taps(const Grid<T>& g, T x, T y, bool cubic) {
    Taps<T> t;
    t.i0 = int(std::floor(x));
    t.j0 = int(std::floor(y));
    const T s = x - T(t.i0), r = y - T(t.j0);
    t.s = s;
    t.r = r;
    const T w[4] = {(1 - s) * (1 - r), s * (1 - r), (1 - s) * r, s * r};
    for (int k = 0; k < 4; ++k) {
        const bool solid = g.is_solid(t.i0 + (k & 1), t.j0 + (k >> 1));
        t.dropped[k] = solid;
        t.w[k] = solid ? T(0) : w[k];
        t.wsum += t.w[k];
        t.any = t.any || !solid;
    }
    t.cubic = cubic && cubic_taps(t.i0, t.j0, 0, g.W + 1, g.H + 1, [&](int i, int j) { return g.is_solid(i, j); });
    return t;
}

// The monotone cubic over the 4x4 taps when they are kept, else bilinear: over the kept taps
// renormalised (the tracing velocity, `ghosts` false), or over all four with the dropped ones
// holding their ghost_tap (the advected plane in the schemes' stages); `fallback` where no tap
// is kept.
template <class T>
T interpolate(const Grid<T>& g, const Plane<T>& x, const Taps<T>& t, T fallback, bool ghosts = false) {
    if (t.cubic) {
        T column[4];
        for (int k = 0; k < 4; ++k) {
            auto at = [&](int di) { return x[std::size_t(g.idx(t.i0 + di, t.j0 - 1 + k))]; };
            column[k] = monotone_hermite(at(-1), at(0), at(1), at(2), t.s);
        }
        return monotone_hermite(column[0], column[1], column[2], column[3], t.r);
    }
    if (ghosts) {
        if (!t.any) return fallback;
        const T w[4] = {(1 - t.s) * (1 - t.r), t.s * (1 - t.r), (1 - t.s) * t.r, t.s * t.r};
        T value = 0;
        for (int k = 0; k < 4; ++k) {
            const int i = t.i0 + (k & 1), j = t.j0 + (k >> 1);
            value += w[k] * (t.dropped[k] ? ghost_tap(g, x, t.axis, i, j) : x[std::size_t(g.idx(i, j))]);
        }
        return value;
    }
    if (t.wsum < T(1e-6)) return fallback;
    T value = 0;
    for (int k = 0; k < 4; ++k) value += t.w[k] * x[std::size_t(g.idx(t.i0 + (k & 1), t.j0 + (k >> 1)))];
    return value / t.wsum;
}

// The limiter's range: a velocity plane's four taps with their ghosts (the reflected normal
// component bounds the flow towards a solid), a cell plane's (a dye's) kept taps only.
template <class T>
std::pair<T, T> tap_range(const Grid<T>& g, const Plane<T>& x, const Taps<T>& t) {
    T lo = T(INFINITY), hi = T(-INFINITY);
    for (int k = 0; k < 4; ++k) {
        const int i = t.i0 + (k & 1), j = t.j0 + (k >> 1);
        if (t.dropped[k] && t.axis < 0) continue;
        const T value = t.dropped[k] ? ghost_tap(g, x, t.axis, i, j) : x[std::size_t(g.idx(i, j))];
        lo = std::min(lo, value);
        hi = std::max(hi, value);
    }
    return {lo, hi};
}

template <class T>
std::pair<T, T> clamp_domain(const Grid<T>& g, T x, T y) {
    return {std::clamp(x, T(0.5), T(g.W) + T(0.5)), std::clamp(y, T(0.5), T(g.H) + T(0.5))};
}

// From (x, y) with velocity vel there, over sign * dt (Euler, or the midpoint rule).
template <class T>
std::pair<T, T> trace(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, T x, T y, std::pair<T, T> vel, T dt,
                      T sign, Backtrace backtrace) {
    if (backtrace == Backtrace::Rk2) {
        const auto mid = clamp_domain(g, x + sign * (dt * vel.first / (2 * g.h)), y + sign * (dt * vel.second / (2 * g.h)));
        vel = mac_velocity_at(g, u, v, mid.first, mid.second, vel);
    }
    return clamp_domain(g, x + sign * (dt * vel.first / g.h), y + sign * (dt * vel.second / g.h));
}

// One plane advected by MAC (u, v): the points are the fluid cells (axis -1) or the fluid faces
// of plane `axis`; `taps` maps a point to the taps of that plane.
template <class T, class TapsAt>
void advect_points(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u, const Plane<T>& v, T dt,
                   const AdvectScheme& scheme, int axis, TapsAt taps) {
    const auto n = std::size_t(g.cells());
    auto point = [&](int i, int j) {
        return std::pair<T, T>{T(i) + (axis == 0 ? T(0.5) : T(0)), T(j) + (axis == 1 ? T(0.5) : T(0))};
    };
    auto solid = [&](int i, int j) { return axis < 0 ? g.is_solid(i, j) : mac_face_solid(g, axis, i, j); };
    auto traced = [&](int i, int j, T sign) {
        const auto p = point(i, j);
        const auto vel = mac_velocity_at(g, u, v, p.first, p.second);
        const auto q = trace(g, u, v, p.first, p.second, vel, dt, sign, scheme.backtrace);
        return taps(q.first, q.second);
    };
    Plane<T> ahead(n, T(0));   // A(src)
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!solid(i, j)) ahead[c] = interpolate(g, src, traced(i, j, T(-1)), src[c], true);
        }
    if (scheme.advection == Advection::SemiLagrangian) {
        dst = std::move(ahead);
        return;
    }
    dst.assign(n, T(0));
    if (scheme.advection == Advection::MacCormack) {
        for (int j = 1; j <= g.H; ++j)
            for (int i = 1; i <= g.W; ++i) {
                const auto c = std::size_t(g.idx(i, j));
                if (solid(i, j)) continue;
                const Taps<T> back = traced(i, j, T(-1)), fwd = traced(i, j, T(1));
                if (!(back.any && fwd.any)) {
                    dst[c] = ahead[c];
                    continue;
                }
                const auto range = tap_range(g, src, back);
                dst[c] = std::clamp(ahead[c] + (src[c] - interpolate(g, ahead, fwd, ahead[c], true)) / 2, range.first, range.second);
            }
        return;
    }
    Plane<T> mid(n, T(0));   // BFECC's phi~
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (solid(i, j)) continue;
            const Taps<T> fwd = traced(i, j, T(1));
            mid[c] = fwd.any ? src[c] + (src[c] - interpolate(g, ahead, fwd, ahead[c], true)) / 2 : src[c];
        }
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (solid(i, j)) continue;
            const Taps<T> back = traced(i, j, T(-1));
            if (!back.any) {
                dst[c] = ahead[c];
                continue;
            }
            const auto range = tap_range(g, src, back);
            dst[c] = std::clamp(interpolate(g, mid, back, mid[c], true), range.first, range.second);
        }
}

}  // namespace

template <class T>
std::pair<T, T> mac_velocity_at(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v, T x, T y,
                                std::pair<T, T> fallback) {
    return {interpolate(g, u, face_taps(g, 0, x, y), fallback.first),
            interpolate(g, v, face_taps(g, 1, x, y), fallback.second)};
}

template <class T>
void mac_advect_scalar(const Grid<T>& g, Plane<T>& dst, const Plane<T>& src, const Plane<T>& u, const Plane<T>& v,
                       T dt, const AdvectScheme& scheme) {
    const bool cubic = scheme.interpolation == Interpolation::MonotoneCubic;
    advect_points(g, dst, src, u, v, dt, scheme, -1, [&](T x, T y) { return cell_taps(g, x, y, cubic); });
}

template <class T>
void mac_advect_velocity(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T dt, const AdvectScheme& scheme) {
    const Plane<T> u0 = u, v0 = v;   // both traced with the old faces
    const bool cubic = scheme.interpolation == Interpolation::MonotoneCubic;
    advect_points(g, u, u0, u0, v0, dt, scheme, 0, [&](T x, T y) { return face_taps(g, 0, x, y, cubic); });
    advect_points(g, v, v0, u0, v0, dt, scheme, 1, [&](T x, T y) { return face_taps(g, 1, x, y, cubic); });
}

template <class T>
void mac_advect_velocity_by(const Grid<T>& g, Plane<T>& u, Plane<T>& v, const Plane<T>& su, const Plane<T>& sv,
                            const Plane<T>& bu, const Plane<T>& bv, T dt, const AdvectScheme& scheme) {
    const bool cubic = scheme.interpolation == Interpolation::MonotoneCubic;
    advect_points(g, u, su, bu, bv, dt, scheme, 0, [&](T x, T y) { return face_taps(g, 0, x, y, cubic); });
    advect_points(g, v, sv, bu, bv, dt, scheme, 1, [&](T x, T y) { return face_taps(g, 1, x, y, cubic); });
}

template <class T>
void mac_add_velocity_source(const Grid<T>& g, Plane<T>& u, Plane<T>& v, glm::dvec2 pos, T radius, glm::dvec2 dv) {
    const T r2 = radius * radius;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i)
            for (int axis = 0; axis < 2; ++axis) {
                if (mac_face_solid(g, axis, i, j)) continue;
                const T fx = (axis == 0 ? T(i) : T(i) - T(0.5)) * g.h, fy = (axis == 0 ? T(j) - T(0.5) : T(j)) * g.h;
                const T dx = fx - T(pos.x), dy = fy - T(pos.y), d2 = dx * dx + dy * dy;
                if (d2 > 9 * r2) continue;
                Plane<T>& x = axis == 0 ? u : v;
                x[std::size_t(g.idx(i, j))] += std::exp(-d2 / r2) * T(axis == 0 ? dv.x : dv.y);
            }
}

template <class T>
void mac_vel_step(const Grid<T>& g, Plane<T>& u, Plane<T>& v, T viscosity, T dt, int diffusion_iterations,
                  int pressure_iterations, Solver solver, Plane<T>* warm_first, Plane<T>* warm_second,
                  const AdvectScheme& scheme, int rounds, VelocityStep step) {
    const T a = viscosity * dt / (g.h * g.h);
    if (a != 0) {
        const Plane<T> u0 = u, v0 = v;
        mac_diffuse(g, 0, u, u0, a, diffusion_iterations, solver);
        mac_diffuse(g, 1, v, v0, a, diffusion_iterations, solver);
    }
    if (step == VelocityStep::Reflection) {
        mac_advect_velocity(g, u, v, dt / 2, scheme);
        const Plane<T> uh = u, vh = v;   // u_{1/2}
        mac_project(g, u, v, pressure_iterations, solver, warm_first, rounds);
        const Plane<T> up = u, vp = v;   // its projection, the tracer of the second half
        Plane<T> ur(u.size()), vr(v.size());
        for (std::size_t c = 0; c < u.size(); ++c) {
            ur[c] = 2 * up[c] - uh[c];
            vr[c] = 2 * vp[c] - vh[c];
        }
        mac_advect_velocity_by(g, u, v, ur, vr, up, vp, dt / 2, scheme);
        mac_project(g, u, v, pressure_iterations, solver, warm_second, rounds);
        return;
    }
    mac_project(g, u, v, pressure_iterations, solver, warm_first, rounds);
    mac_advect_velocity(g, u, v, dt, scheme);
    mac_project(g, u, v, pressure_iterations, solver, warm_second, rounds);
}

template <class T>
void mac_dens_step(const Grid<T>& g, Plane<T>& x, const Plane<T>& u, const Plane<T>& v, T diffusion, T dt,
                   int diffusion_iterations, Solver solver, bool moving, const AdvectScheme& scheme, bool conserve) {
    const T a = diffusion * dt / (g.h * g.h);
    if (a != 0) {
        const Plane<T> x0 = x;
        diffuse(g, PlaneKind::Scalar, x, x0, a, diffusion_iterations, solver);
    }
    if (!moving) return;
    const Plane<T> x0 = x;
    mac_advect_scalar(g, x, x0, u, v, dt, scheme);
    if (conserve) conserve_total(g, x, fluid_sum(g, x0));
}

template <class T>
T mac_face_norm(const Grid<T>& g, const Plane<T>& u, const Plane<T>& v) {
    T sum = 0;
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!mac_face_solid(g, 0, i, j)) sum += u[c] * u[c];
            if (!mac_face_solid(g, 1, i, j)) sum += v[c] * v[c];
        }
    return std::sqrt(sum);
}

#define SLOSH_MAC_INSTANTIATE(T)                                                                                  \
    template bool mac_face_solid<T>(const Grid<T>&, int, int, int);                                              \
    template void mac_zero_solid_faces<T>(const Grid<T>&, Plane<T>&, Plane<T>&);                                  \
    template void mac_divergence<T>(const Grid<T>&, const Plane<T>&, const Plane<T>&, Plane<T>&);                 \
    template void mac_subtract_gradient<T>(const Grid<T>&, Plane<T>&, Plane<T>&, const Plane<T>&);                \
    template void mac_project<T>(const Grid<T>&, Plane<T>&, Plane<T>&, int, Solver, Plane<T>*, int);              \
    template void mac_diffuse<T>(const Grid<T>&, int, Plane<T>&, const Plane<T>&, T, int, Solver);                \
    template std::pair<T, T> mac_velocity_at<T>(const Grid<T>&, const Plane<T>&, const Plane<T>&, T, T,           \
                                                std::pair<T, T>);                                                 \
    template void mac_advect_scalar<T>(const Grid<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&,               \
                                       const Plane<T>&, T, const AdvectScheme&);                                  \
    template void mac_advect_velocity<T>(const Grid<T>&, Plane<T>&, Plane<T>&, T, const AdvectScheme&);           \
    template void mac_advect_velocity_by<T>(const Grid<T>&, Plane<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&, \
                                            const Plane<T>&, const Plane<T>&, T, const AdvectScheme&);            \
    template void mac_add_velocity_source<T>(const Grid<T>&, Plane<T>&, Plane<T>&, glm::dvec2, T, glm::dvec2);    \
    template void mac_vel_step<T>(const Grid<T>&, Plane<T>&, Plane<T>&, T, T, int, int, Solver, Plane<T>*,        \
                                  Plane<T>*, const AdvectScheme&, int, VelocityStep);                                         \
    template void mac_dens_step<T>(const Grid<T>&, Plane<T>&, const Plane<T>&, const Plane<T>&, T, T, int, Solver,  \
                                   bool, const AdvectScheme&, bool);                                              \
    template T mac_face_norm<T>(const Grid<T>&, const Plane<T>&, const Plane<T>&);

SLOSH_MAC_INSTANTIATE(float)
SLOSH_MAC_INSTANTIATE(double)

#undef SLOSH_MAC_INSTANTIATE

}  // namespace slosh::reference
