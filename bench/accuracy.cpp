// `slosh-bench accuracy`: every grid knob that trades error for cost (pressure solver x
// iterations x warm start, diffusion iterations, advection scheme x interpolation, conserve)
// on three cases with known answers, error against GPU ms per step, the Pareto front marked;
// then the default scene's GPU cost with Stam's settings, as shipped, and with the engine's
// defaults, in the same run (docs/accuracy.md "Choosing the grid knobs", docs/benchmarks.md).
//
// The cases (analytic answers from tests/support/analytic.hpp):
//   vortex    Taylor-Green, one cell on the unit box (free-slip walls are streamlines), viscous:
//             the exact answer decays as exp(-2 nu k^2 t). Error: relative L2 of (u, v).
//   obstacle  Taylor-Green with 2 x 2 cells, inviscid, its top-right cell a solid box: the box's
//             faces are streamlines of the flow, so the free-slip obstacle leaves the analytic
//             (steady) solution unchanged and the exact answer is the initial field, round a
//             re-entrant corner. Error: relative L2 of (u, v).
//   disc      Zalesak's slotted disc and a smooth Gaussian hump, two dye layers, carried once
//             round by a prescribed rigid rotation (the velocity is not stepped: only the dye
//             knobs act). Error: L1 of the disc / its mass; relative L2 of the hump.
//   layout    vortex and obstacle on both grid.layout values (Stam's collocated, the staggered
//             MAC), Stam's knobs, the defaults, multigrid to convergence and the monotone
//             cubic, at N/2, N and 2N with dt scaled with h over the same time span: the
//             error, its order as h halves, and the divergence each layout leaves (its own
//             discrete divergence).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/common.hpp"
#include "bench/options.hpp"
#include "gpu/context.hpp"
#include "gpu/recorder.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"
#include "reference/grid_reference.hpp"
#include "slosh/simulation.hpp"
#include "tests/support/analytic.hpp"

namespace slosh::bench {

namespace {

using json = nlohmann::json;
using reference::Plane;

// --- the knobs -----------------------------------------------------------------------

struct Knobs {
    Solver solver = Solver::Jacobi;
    int iterations = 40;
    bool warm = false;
    int diffusion_iterations = 20;
    Advection advection = Advection::SemiLagrangian;
    Interpolation interpolation = Interpolation::Linear;
    bool conserve = false;   // dye layers only (the disc)
    float tolerance = 0.0f;  // grid.pressure_tolerance (0: the fixed count)
    Backtrace backtrace = Backtrace::Euler;
    VelocityStep split = VelocityStep::Stam;   // grid.velocity_step
    float diffusion_tolerance = 0.0f;          // grid.diffusion_tolerance (0: diffusion_iterations sweeps)
};

Knobs stam_knobs() {
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);
    return {g.solver, g.pressure_iterations, g.pressure_warm_start, g.diffusion_iterations, g.advection, g.interpolation, false,
            g.pressure_tolerance, g.backtrace, g.velocity_step, g.diffusion_tolerance};
}

Knobs default_knobs() {
    const GridConfig g;
    return {g.solver, g.pressure_iterations, g.pressure_warm_start, g.diffusion_iterations, g.advection, g.interpolation, false,
            g.pressure_tolerance, g.backtrace, g.velocity_step, g.diffusion_tolerance};
}

void apply(const Knobs& k, GridConfig& g) {
    g.solver = k.solver;
    g.pressure_iterations = k.iterations;
    g.pressure_warm_start = k.warm;
    g.diffusion_iterations = k.diffusion_iterations;
    g.advection = k.advection;
    g.interpolation = k.interpolation;
    g.pressure_tolerance = k.tolerance;
    g.backtrace = k.backtrace;
    g.velocity_step = k.split;
    g.diffusion_tolerance = k.diffusion_tolerance;
    for (DyeLayer& l : g.layers) l.conserve = k.conserve;
}

bool same(const Knobs& a, const Knobs& b) {
    return a.solver == b.solver && a.iterations == b.iterations && a.warm == b.warm &&
           a.diffusion_iterations == b.diffusion_iterations && a.advection == b.advection &&
           a.interpolation == b.interpolation && a.conserve == b.conserve && a.tolerance == b.tolerance &&
           a.backtrace == b.backtrace && a.split == b.split && a.diffusion_tolerance == b.diffusion_tolerance;
}

const char* solver_name(Solver s) {
    return s == Solver::Jacobi ? "jacobi" : s == Solver::RedBlackGaussSeidel ? "rbgs" : "multigrid";
}
const char* advection_name(Advection a) {
    return a == Advection::SemiLagrangian ? "semi_lagrangian" : a == Advection::MacCormack ? "maccormack" : "bfecc";
}
const char* interpolation_name(Interpolation i) { return i == Interpolation::Linear ? "linear" : "monotone_cubic"; }

json knobs_json(const Knobs& k) {
    return {{"solver", solver_name(k.solver)},     {"pressure_iterations", k.iterations},
            {"pressure_warm_start", k.warm},       {"diffusion_iterations", k.diffusion_iterations},
            {"advection", advection_name(k.advection)}, {"interpolation", interpolation_name(k.interpolation)},
            {"conserve", k.conserve},              {"pressure_tolerance", k.tolerance},
            {"backtrace", k.backtrace == Backtrace::Rk2 ? "rk2" : "euler"},
            {"velocity_step", k.split == VelocityStep::Reflection ? "reflection" : "stam"},
            {"diffusion_tolerance", k.diffusion_tolerance}};
}

std::string label(const Knobs& k) {
    return std::string(solver_name(k.solver)) + " " + std::to_string(k.iterations) + (k.warm ? " warm" : " cold") +
           " d" + std::to_string(k.diffusion_iterations) + (k.diffusion_tolerance > 0 ? " auto " : " ") +
           advection_name(k.advection) + " " +
           interpolation_name(k.interpolation) + (k.conserve ? " conserve" : "") +
           (k.tolerance > 0 ? " tol " + std::to_string(k.tolerance).substr(0, 6) : "") +
           (k.backtrace == Backtrace::Rk2 ? " rk2" : "") + (k.split == VelocityStep::Reflection ? " reflection" : "");
}

// The pressure axis: solver x iterations (V-cycles for multigrid), each cold and warm.
struct PressureSetting {
    Solver solver;
    int iterations;
};
std::vector<PressureSetting> pressure_axis(bool quick) {
    std::vector<PressureSetting> out;
    const auto add = [&](Solver s, std::initializer_list<int> its) {
        for (int it : its) out.push_back({s, it});
    };
    if (quick) {
        add(Solver::Jacobi, {10, 40});
        add(Solver::Multigrid, {1});
        return out;
    }
    add(Solver::Jacobi, {10, 20, 30, 40, 80});
    add(Solver::RedBlackGaussSeidel, {5, 10, 20});
    add(Solver::Multigrid, {1, 2});
    return out;
}

// The velocity cases' sweep: the pressure axis x warm start with each advection scheme (cold
// only with Stam's scheme: warm start is free and was never worse in a full sweep), then the
// diffusion iterations at Stam's pressure and at the defaults' (where the case diffuses).
std::vector<Knobs> velocity_sweep(bool quick, bool viscous) {
    struct Scheme {
        Advection a;
        Interpolation i;
    };
    std::vector<Scheme> schemes{{Advection::SemiLagrangian, Interpolation::Linear},
                                {Advection::MacCormack, Interpolation::Linear},
                                {Advection::Bfecc, Interpolation::Linear},
                                {Advection::SemiLagrangian, Interpolation::MonotoneCubic}};
    if (quick) schemes.resize(2);
    std::vector<Knobs> out;
    for (const Scheme& s : schemes)
        for (const PressureSetting& p : pressure_axis(quick))
            for (bool warm : {false, true}) {
                if (!warm && (s.a != Advection::SemiLagrangian || s.i != Interpolation::Linear)) continue;
                Knobs k = stam_knobs();
                k.solver = p.solver;
                k.iterations = p.iterations;
                k.warm = warm;
                k.advection = s.a;
                k.interpolation = s.i;
                out.push_back(k);
                // The advection-reflection split (grid.velocity_step) beside the warm Jacobi
                // (up to 40) and multigrid rows of the schemes that make the front.
                const bool twin = warm && s.a != Advection::Bfecc && p.solver != Solver::RedBlackGaussSeidel &&
                                  !(p.solver == Solver::Jacobi && p.iterations > 40);
                if (twin) {
                    k.split = VelocityStep::Reflection;
                    out.push_back(k);
                }
            }
    if (viscous)
        for (const Knobs& base : {stam_knobs(), default_knobs()})
            for (int d : {2, 5, 10, 40}) {
                Knobs k = base;
                k.diffusion_iterations = d;
                out.push_back(k);
            }
    // The defaults and Stam's, whatever the axes hold.
    for (const Knobs& k : {stam_knobs(), default_knobs()})
        if (std::none_of(out.begin(), out.end(), [&](const Knobs& o) { return same(o, k); })) out.push_back(k);
    return out;
}

std::vector<Knobs> dye_sweep(bool quick) {
    std::vector<Knobs> out;
    for (Advection a : {Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc})
        for (Interpolation in : {Interpolation::Linear, Interpolation::MonotoneCubic})
            for (bool conserve : {false, true}) {
                if (quick && (in == Interpolation::MonotoneCubic || conserve)) continue;
                Knobs k = stam_knobs();
                k.advection = a;
                k.interpolation = in;
                k.conserve = conserve;
                out.push_back(k);
            }
    const Knobs d = default_knobs();
    if (std::none_of(out.begin(), out.end(), [&](const Knobs& o) { return same(o, d); })) out.push_back(d);
    return out;
}

// --- running and timing ---------------------------------------------------------------

struct Timed {
    double gpu_ms_per_step = 0;       // median over chunks of GPU ms per step (timestamps)
    double dispatches_per_step = 0;
};

// Records `steps` steps in chunks of `chunk`, one submission each with GPU timestamps: the
// median chunk's GPU ms per step (the first chunk, which pays for pipeline compilation on
// lavapipe, is the high outlier the median drops).
Timed run_timed(gpu::Context& ctx, const gpu::Buffer& status, int steps, int chunk,
                const std::function<void(gpu::Recorder&, int)>& step) {
    std::vector<double> ms;
    std::uint64_t dispatches = 0;
    for (int s0 = 0; s0 < steps; s0 += chunk) {
        const int n = std::min(chunk, steps - s0);
        gpu::TimestampPool pool(ctx, std::uint32_t(64 * n + 2));
        std::uint32_t stamps = 0;
        ctx.run_now([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(cmd, status.address(), &pool);
            for (int k = 0; k < n; ++k) step(rec, s0 + k);
            rec.finish();
            stamps = rec.timestamps_written();
            dispatches += rec.dispatch_count();
        });
        ms.push_back(pool.read(stamps).back() * 1e-6 / n);
    }
    std::sort(ms.begin(), ms.end());
    return {ms[ms.size() / 2], double(dispatches) / steps};
}

std::vector<float> to_float(std::initializer_list<const Plane<double>*> planes) {
    std::vector<float> out;
    for (const Plane<double>* p : planes)
        for (double x : *p) out.push_back(float(x));
    return out;
}

Emitter dormant_force() {   // makes the grid allocate its velocity; never fires
    Emitter e;
    e.position = {0.5f, 0.5f};
    e.radius = 0.01f;
    e.force = {1.0f, 0.0f};
    e.start = 1e6f;
    return e;
}

// sqrt(sum |x - ref|^2 / sum |ref|^2) over the fluid cells of both planes of `vel`.
double velocity_error(const reference::Grid<double>& g, const std::vector<float>& vel, const Plane<double>& u,
                      const Plane<double>& v) {
    double num = 0, den = 0;
    const std::size_t c = u.size();
    for (std::size_t k = 0; k < c; ++k) {
        if (g.solid[k]) continue;
        const double du = double(vel[k]) - u[k], dv = double(vel[c + k]) - v[k];
        num += du * du + dv * dv;
        den += u[k] * u[k] + v[k] * v[k];
    }
    return std::sqrt(num / std::max(den, 1e-300));
}

// --- the cases ---------------------------------------------------------------------------

struct CaseSetup {
    std::string name, what;
    int n = 64, steps = 100;
    double dt = 1.0 / 60;
};

// A Taylor-Green flow stepped `steps` times with knobs k; returns the row.
json run_taylor_green(gpu::Context& ctx, const gpu::Buffer& status, const CaseSetup& c, const Knobs& k,
                      const analytic::TaylorGreen& tg, const std::vector<Obstacle>& obstacles) {
    GridConfig cfg;
    cfg.width = cfg.height = c.n;
    cfg.viscosity = float(tg.nu);
    cfg.obstacles = obstacles;
    cfg.emitters = {dormant_force()};
    apply(k, cfg);
    const reference::Grid<double> g(cfg);
    const Plane<double> u0 = analytic::sample(g, [&](glm::dvec2 p) { return tg.u(p, 0); });
    const Plane<double> v0 = analytic::sample(g, [&](glm::dvec2 p) { return tg.v(p, 0); });
    grid::GridFluid fluid(ctx, cfg, float(c.dt), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    const Timed t = run_timed(ctx, status, c.steps, 10, [&](gpu::Recorder& rec, int s) { fluid.record_step(rec, s * c.dt, s); });
    const double T = c.steps * c.dt;
    const Plane<double> ue = analytic::sample(g, [&](glm::dvec2 p) { return tg.u(p, T); });
    const Plane<double> ve = analytic::sample(g, [&](glm::dvec2 p) { return tg.v(p, T); });
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const bool finite = std::all_of(vel.begin(), vel.end(), [](float x) { return std::isfinite(x); });
    json row = knobs_json(k);
    row["gpu_ms_per_step"] = t.gpu_ms_per_step;
    row["dispatches_per_step"] = t.dispatches_per_step;
    row["error"] = finite ? velocity_error(g, vel, ue, ve) : INFINITY;
    if (k.tolerance > 0) {
        // Where the last step's two solves stopped (sweeps or V-cycles).
        row["last_step_used"] = {fluid.pressure_stop(0).used, fluid.pressure_stop(1).used};
    }
    return row;
}

// The disc: two layers carried once round at CFL `cfl` (at r = 0.5 m) by a rigid rotation.
json run_disc(gpu::Context& ctx, const gpu::Buffer& status, int n, double cfl, const Knobs& k) {
    const double pi = std::numbers::pi, omega = 2 * pi, h = 1.0 / n;
    const int steps = int(std::ceil(omega * 0.5 / (cfl * h)));
    GridConfig cfg;
    cfg.width = cfg.height = n;
    cfg.emitters = {dormant_force()};
    cfg.layers = {{"disc", {1, 1, 1}, 0.0f}, {"hump", {1, 1, 1}, 0.0f}};
    apply(k, cfg);
    const reference::Grid<double> g(cfg);
    Plane<double> u(std::size_t(g.cells()), 0.0), v = u, disc = u, hump = u;
    for (int j = 1; j <= n; ++j)
        for (int i = 1; i <= n; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            const double x = (i - 0.5) * h, y = (j - 0.5) * h;
            u[c] = -omega * (y - 0.5);
            v[c] = omega * (x - 0.5);
            const double dx = x - 0.5, dy = y - 0.75;
            disc[c] = (dx * dx + dy * dy <= 0.15 * 0.15 && !(std::abs(dx) <= 0.025 && y <= 0.85)) ? 1.0 : 0.0;
            const double ex = x - 0.5, ey = y - 0.25;   // the hump, opposite the disc
            hump[c] = std::exp(-(ex * ex + ey * ey) / (2 * 0.06 * 0.06));
        }
    grid::GridFluid fluid(ctx, cfg, float(1.0 / steps), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u, &v}));
    fluid.upload(grid::FieldId::Dye, to_float({&disc, &hump}));
    const Timed t = run_timed(ctx, status, steps, std::max(1, steps / 10),
                              [&](gpu::Recorder& rec, int s) { fluid.record_density_step(rec, s); });
    const std::vector<float> dye = fluid.download(grid::FieldId::Dye);
    const std::size_t cells = disc.size();
    double l1 = 0, mass = 0, num = 0, den = 0, m_disc = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        l1 += std::abs(double(dye[c]) - disc[c]);
        mass += disc[c];
        m_disc += double(dye[c]);
        const double d = double(dye[cells + c]) - hump[c];
        num += d * d;
        den += hump[c] * hump[c];
    }
    json row = knobs_json(k);
    row["cfl"] = cfl;
    row["steps"] = steps;
    row["gpu_ms_per_step"] = t.gpu_ms_per_step;
    row["dispatches_per_step"] = t.dispatches_per_step;
    row["error"] = l1 / mass;   // the disc: the case's error
    row["disc_l1"] = l1 / mass;
    row["disc_loss"] = (mass - m_disc) / mass;
    row["hump_l2"] = std::sqrt(num / den);
    return row;
}

// --- the layouts: collocated against MAC --------------------------------------------------

// f at the faces (u(i, j) at (i h, (j - 1/2) h), v(i, j) at ((i - 1/2) h, j h)), solid faces 0.
std::pair<Plane<double>, Plane<double>> sample_faces(const reference::Grid<double>& g,
                                                     const std::function<double(glm::dvec2)>& fu,
                                                     const std::function<double(glm::dvec2)>& fv) {
    const auto n = std::size_t(g.cells());
    Plane<double> u(n, 0.0), v(n, 0.0);
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            u[c] = fu(glm::dvec2(i * g.h, (j - 0.5) * g.h));
            v[c] = fv(glm::dvec2((i - 0.5) * g.h, j * g.h));
        }
    reference::mac_zero_solid_faces(g, u, v);
    return {u, v};
}

// velocity_error over the fluid faces.
double face_error(const reference::Grid<double>& g, const std::vector<float>& vel, const Plane<double>& u,
                  const Plane<double>& v) {
    const auto n = std::size_t(g.cells());
    double num = 0, den = 0;
    for (int j = 0; j < g.H + 2; ++j)
        for (int i = 0; i < g.W + 2; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            if (!reference::mac_face_solid(g, 0, i, j)) {
                num += (double(vel[c]) - u[c]) * (double(vel[c]) - u[c]);
                den += u[c] * u[c];
            }
            if (!reference::mac_face_solid(g, 1, i, j)) {
                num += (double(vel[n + c]) - v[c]) * (double(vel[n + c]) - v[c]);
                den += v[c] * v[c];
            }
        }
    return std::sqrt(num / std::max(den, 1e-300));
}

const char* layout_name(GridLayout l) { return l == GridLayout::Mac ? "mac" : "collocated"; }

// A Taylor-Green case on `layout`, steps at dt = c.dt * c.n0 / n over c.steps * n / c.n0 steps
// (CFL and time span fixed as h halves). Also the layout's own discrete divergence after the
// last step (compact for MAC, Stam's 2h differences for collocated), max |div| h / max |u| and
// its RMS over the fluid cells likewise scaled.
json run_layout(gpu::Context& ctx, const gpu::Buffer& status, const CaseSetup& c, int n, const Knobs& k,
                GridLayout layout, const analytic::TaylorGreen& tg, const std::vector<Obstacle>& obstacles) {
    GridConfig cfg;
    cfg.layout = layout;
    cfg.width = cfg.height = n;
    cfg.viscosity = float(tg.nu);
    cfg.obstacles = obstacles;
    cfg.emitters = {dormant_force()};
    apply(k, cfg);
    const reference::Grid<double> g(cfg);
    const double dt = c.dt * double(c.n) / n;
    const int steps = c.steps * n / c.n;
    const double T = steps * dt;
    const bool mac = layout == GridLayout::Mac;
    auto at = [&](double t) {
        if (mac)
            return sample_faces(g, [&](glm::dvec2 p) { return tg.u(p, t); }, [&](glm::dvec2 p) { return tg.v(p, t); });
        return std::pair{analytic::sample(g, [&](glm::dvec2 p) { return tg.u(p, t); }),
                         analytic::sample(g, [&](glm::dvec2 p) { return tg.v(p, t); })};
    };
    const auto [u0, v0] = at(0);
    grid::GridFluid fluid(ctx, cfg, float(dt), {});
    fluid.upload(grid::FieldId::Velocity, to_float({&u0, &v0}));
    const Timed t = run_timed(ctx, status, steps, 10, [&](gpu::Recorder& rec, int s) { fluid.record_step(rec, s * dt, s); });
    const auto [ue, ve] = at(T);
    const std::vector<float> vel = fluid.download(grid::FieldId::Velocity);
    const bool finite = std::all_of(vel.begin(), vel.end(), [](float x) { return std::isfinite(x); });
    const auto cells = std::size_t(g.cells());
    const Plane<double> u(vel.begin(), vel.begin() + std::ptrdiff_t(cells)), v(vel.begin() + std::ptrdiff_t(cells), vel.end());
    Plane<double> div;
    if (mac)
        reference::mac_divergence(g, u, v, div);
    else
        reference::divergence(g, u, v, div);
    double peak = 0, worst = 0, sq = 0;
    int fluid_cells = 0;
    for (std::size_t q = 0; q < cells; ++q) {
        peak = std::max({peak, std::abs(u[q]), std::abs(v[q])});
        if (g.solid[q]) continue;
        worst = std::max(worst, std::abs(div[q]));
        sq += div[q] * div[q];
        ++fluid_cells;
    }
    json row = knobs_json(k);
    row["layout"] = layout_name(layout);
    row["n"] = n;
    row["dt"] = dt;
    row["steps"] = steps;
    row["gpu_ms_per_step"] = t.gpu_ms_per_step;
    row["dispatches_per_step"] = t.dispatches_per_step;
    row["error"] = finite ? (mac ? face_error(g, vel, ue, ve) : velocity_error(g, vel, ue, ve)) : INFINITY;
    row["div_max_h_over_u"] = worst * g.h / std::max(peak, 1e-300);
    row["div_rms_h_over_u"] = std::sqrt(sq / std::max(1, fluid_cells)) * g.h / std::max(peak, 1e-300);
    return row;
}

// Marks "pareto": true on the rows no other row beats in both GPU ms and error.
void mark_front(json& rows) {
    for (json& r : rows) {
        const double ms = r["gpu_ms_per_step"], e = r["error"];
        bool dominated = false;
        for (const json& o : rows) {
            const double oms = o["gpu_ms_per_step"], oe = o["error"];
            if (oms <= ms && oe <= e && (oms < ms || oe < e)) {
                dominated = true;
                break;
            }
        }
        r["pareto"] = !dominated;
    }
}

bool is_knobs(const json& r, const Knobs& k) {
    return r["solver"] == solver_name(k.solver) && r["pressure_iterations"] == k.iterations &&
           r["pressure_warm_start"] == k.warm && r["diffusion_iterations"] == k.diffusion_iterations &&
           r["advection"] == advection_name(k.advection) && r["interpolation"] == interpolation_name(k.interpolation) &&
           r["conserve"] == k.conserve && r["pressure_tolerance"] == k.tolerance &&
           r["backtrace"] == (k.backtrace == Backtrace::Rk2 ? "rk2" : "euler") &&
           r["velocity_step"] == (k.split == VelocityStep::Reflection ? "reflection" : "stam") &&
           r["diffusion_tolerance"] == k.diffusion_tolerance;
}

// Adds to each row its error, GPU ms and dispatches as ratios to the Stam row of the same
// case (and CFL), and marks the rows of Stam's and of the defaults.
void add_ratios(json& rows, const Knobs& stam) {
    for (json& r : rows) {
        r["is_stam2003"] = is_knobs(r, stam);
        r["is_default"] = is_knobs(r, default_knobs());
        for (const json& s : rows) {
            if (s.value("cfl", 0.0) != r.value("cfl", 0.0) || !is_knobs(s, stam)) continue;
            r["error_vs_stam"] = r["error"].get<double>() / std::max(1e-300, s["error"].get<double>());
            r["gpu_ms_vs_stam"] = r["gpu_ms_per_step"].get<double>() / std::max(1e-300, s["gpu_ms_per_step"].get<double>());
            r["dispatches_vs_stam"] = r["dispatches_per_step"].get<double>() / std::max(1e-300, s["dispatches_per_step"].get<double>());
        }
    }
}

void report(const char* name, const Knobs& k, const json& r) {
    const std::string what = label(k) + (r.contains("cfl") ? " CFL " + std::to_string(r["cfl"].get<double>()).substr(0, 3) : "");
    std::fprintf(stderr, "accuracy %-8s %-60s: GPU %7.3f ms/step, %6.1f dispatches, error %.3e", name, what.c_str(),
                 r["gpu_ms_per_step"].get<double>(), r["dispatches_per_step"].get<double>(), r["error"].get<double>());
    if (r.contains("hump_l2")) std::fprintf(stderr, ", hump L2 %.3e, disc loss %+.2f%%", r["hump_l2"].get<double>(), 100 * r["disc_loss"].get<double>());
    std::fprintf(stderr, "\n");
}

// --- the default scene's cost ------------------------------------------------------------

// The grid of the built-in scene (scenes/default.json: 128 x 64, obstacles, one dye layer, an
// emitter) alone, with the particles and the player taken out: the grid's GPU ms per step
// (median over `frames` profiled frames after a warm-up), for each knob set, `rounds` rounds
// interleaved so that the machine's load falls on all alike; the median round.
json default_scene_cost(const AccuracyBenchOptions& o) {
    struct Variant {
        std::string name;
        std::function<void(GridConfig&)> set;
    };
    const std::vector<Variant> variants{
        {"stam2003", [](GridConfig& g) { apply_grid_preset(g, GridPreset::Stam2003); }},
        {"as_shipped", [](GridConfig&) {}},
        {"defaults", [](GridConfig& g) { apply_grid_preset(g, GridPreset::Default); }},
        {"defaults_stam_split", [](GridConfig& g) {   // the defaults before the reflection
             apply_grid_preset(g, GridPreset::Default);
             g.velocity_step = VelocityStep::Stam;
         }},
    };
    std::vector<std::vector<double>> ms(variants.size());
    std::vector<double> dispatches(variants.size());
    std::vector<json> knobs(variants.size());
    for (int round = 0; round < o.rounds; ++round)
        for (std::size_t k = 0; k < variants.size(); ++k) {
            SceneConfig scene = default_scene();
            scene.particles.reset();
            scene.player.reset();
            variants[k].set(*scene.grid);
            const GridConfig& g = *scene.grid;
            knobs[k] = {{"solver", solver_name(g.solver)},       {"pressure_iterations", g.pressure_iterations},
                        {"pressure_warm_start", g.pressure_warm_start}, {"diffusion_iterations", g.diffusion_iterations},
                        {"advection", advection_name(g.advection)}, {"interpolation", interpolation_name(g.interpolation)},
                        {"velocity_step", g.velocity_step == VelocityStep::Reflection ? "reflection" : "stam"},
                        {"diffusion_tolerance", g.diffusion_tolerance}};
            const std::unique_ptr<Simulation> sim = profiled_simulation(scene, o.device);
            for (int f = 0; f < o.frames; ++f) sim->advance(false);
            sim->finish();
            const Profile p = sim->profile();
            ms[k].push_back(p.median_gpu_ms / std::max(1, scene.time.steps_per_frame));
            dispatches[k] = p.median_dispatches / std::max(1, scene.time.steps_per_frame);
            if (sim->blowup()) throw std::runtime_error("the default scene blew up: " + sim->blowup()->message());
        }
    json out = json::array();
    double stam_ms = 0, stam_dispatches = 0;
    for (std::size_t k = 0; k < variants.size(); ++k) {
        std::sort(ms[k].begin(), ms[k].end());
        const double m = ms[k][ms[k].size() / 2];
        if (k == 0) {
            stam_ms = m;
            stam_dispatches = dispatches[k];
        }
        json row = knobs[k];
        row["variant"] = variants[k].name;
        row["gpu_ms_per_step"] = m;
        row["gpu_ms_rounds"] = ms[k];
        row["dispatches_per_step"] = dispatches[k];
        row["gpu_ms_vs_stam"] = m / stam_ms;
        row["dispatches_vs_stam"] = dispatches[k] / stam_dispatches;
        std::fprintf(stderr, "default scene (grid only) %-10s: %6.2f ms/step (x%.2f Stam's), %5.1f dispatches (x%.2f)\n",
                     variants[k].name.c_str(), m, m / stam_ms, dispatches[k], dispatches[k] / stam_dispatches);
        out.push_back(row);
    }
    return out;
}

bool wanted(const AccuracyBenchOptions& o, const std::string& c) {
    return o.cases.empty() || std::find(o.cases.begin(), o.cases.end(), c) != o.cases.end();
}

}  // namespace

int run_accuracy_bench(const AccuracyBenchOptions& o) {
    if (!output_file_free(o.out, o.overwrite)) return 1;
    for (const std::string& c : o.cases)
        if (c != "vortex" && c != "obstacle" && c != "disc" && c != "scene" && c != "layout" && c != "knobs") {
            std::fprintf(stderr, "slosh-bench accuracy: --cases: \"%s\" is not a case; allowed: vortex, obstacle, disc, scene, layout, knobs\n",
                         c.c_str());
            return 1;
        }
    if (o.n < 16 || o.n > 1024 || o.n % 2) {
        std::fprintf(stderr, "slosh-bench accuracy: --n: %d is out of range; allowed: an even number in 16..1024\n", o.n);
        return 1;
    }
    try {
        json doc = device_stamp(o.device);
        doc["kind"] = "accuracy";
        doc["timing"] = "GPU timestamps, first to last of one submission of 10 steps (the disc: a tenth of its steps), the median submission, ms per step";
        doc["stam2003"] = knobs_json(stam_knobs());
        doc["defaults"] = knobs_json(default_knobs());
        auto ctx_r = gpu::Context::create({o.device, validation_from_env()});
        if (!ctx_r) throw std::runtime_error(ctx_r.error());
        gpu::Context& ctx = **ctx_r;
        gpu::Buffer status(ctx, 16, gpu::Memory::Readback);
        const Knobs stam = stam_knobs();

        const auto velocity_case = [&](const CaseSetup& c, const analytic::TaylorGreen& tg, const std::vector<Obstacle>& obs) {
            json rows = json::array();
            for (const Knobs& k : velocity_sweep(o.quick, tg.nu > 0)) {
                rows.push_back(run_taylor_green(ctx, status, c, k, tg, obs));
                report(c.name.c_str(), k, rows.back());
            }
            add_ratios(rows, stam);
            mark_front(rows);
            json out{{"case", c.name}, {"what", c.what}, {"n", c.n}, {"steps", c.steps}, {"dt", c.dt}, {"rows", rows}};
            // Stam's against the defaults at twice the resolution (the default scene is 128 x 64),
            // the same time span: the sweep's headline at a game grid size.
            CaseSetup big = c;
            big.n = 2 * c.n;
            json pair = json::array();
            for (const Knobs& k : {stam, default_knobs()}) {
                pair.push_back(run_taylor_green(ctx, status, big, k, tg, obs));
                pair.back()["n"] = big.n;
                report((c.name + "@2N").c_str(), k, pair.back());
            }
            add_ratios(pair, stam);
            out["at_2n"] = pair;
            return out;
        };
        if (wanted(o, "vortex")) {
            const analytic::TaylorGreen tg{0.5, 1.0, 1e-3};
            CaseSetup c{"vortex", "Taylor-Green, 1 cell, U 0.5 m/s, nu 1e-3 m^2/s, free-slip box; error: relative L2 of (u, v) vs exp(-2 nu k^2 t) decay", o.n, o.steps, 1.0 / 60};
            doc["cases"].push_back(velocity_case(c, tg, {}));
        }
        if (wanted(o, "obstacle")) {
            const analytic::TaylorGreen tg{0.5, 0.5, 0.0};
            Obstacle box;
            box.min = {0.5f, 0.5f};
            box.max = {1.0f, 1.0f};
            CaseSetup c{"obstacle", "Taylor-Green, 2 x 2 cells, U 0.5 m/s, inviscid, the top-right cell a solid box (its faces are streamlines): steady; error: relative L2 of (u, v) vs the initial field", o.n, o.steps, 1.0 / 60};
            doc["cases"].push_back(velocity_case(c, tg, {box}));
        }
        if (wanted(o, "disc")) {
            json rows = json::array();
            const int n = 2 * o.n;
            for (double cfl : {0.5, 1.0})
                for (const Knobs& k : dye_sweep(o.quick)) {
                    rows.push_back(run_disc(ctx, status, n, cfl, k));
                    report("disc", k, rows.back());
                }
            add_ratios(rows, stam);
            json front0 = json::array(), front1 = json::array();
            for (const json& r : rows) (r["cfl"] == 0.5 ? front0 : front1).push_back(r);
            mark_front(front0);
            mark_front(front1);
            rows = json::array();
            for (const json& r : front0) rows.push_back(r);
            for (const json& r : front1) rows.push_back(r);
            doc["cases"].push_back({{"case", "disc"},
                                    {"what", "Zalesak's slotted disc (L1 / mass: the error) and a Gaussian hump (s 0.06 m; hump_l2) turned once round by a rigid rotation, dye steps only; Pareto front per CFL"},
                                    {"n", n},
                                    {"rows", rows}});
        }
        if (wanted(o, "knobs")) {
            // grid.pressure_tolerance (a residual stop under a cap, warm) and grid.backtrace on
            // the velocity cases, and the RK2 back-trace on the disc: each beside the defaults.
            std::vector<Knobs> vk{stam, default_knobs()};
            Knobs rk2 = default_knobs();
            rk2.backtrace = Backtrace::Rk2;
            vk.push_back(rk2);
            for (const auto& [solver, cap, tols] :
                 std::vector<std::tuple<Solver, int, std::vector<float>>>{{Solver::Jacobi, 80, {1e-1f, 3e-2f, 1e-2f}},
                                                                         {Solver::Multigrid, 4, {1e-1f, 1e-2f, 1e-3f}}})
                for (float tol : tols) {
                    Knobs k = default_knobs();
                    k.solver = solver;
                    k.iterations = cap;
                    k.tolerance = tol;
                    vk.push_back(k);
                }
            Obstacle box;
            box.min = {0.5f, 0.5f};
            box.max = {1.0f, 1.0f};
            const std::vector<std::tuple<std::string, analytic::TaylorGreen, std::vector<Obstacle>>> cases{
                {"vortex", {0.5, 1.0, 1e-3}, {}}, {"obstacle", {0.5, 0.5, 0.0}, {box}}};
            json out = json::array();
            for (const auto& [name, tg, obs] : cases) {
                const CaseSetup c{name, "", o.n, o.steps, 1.0 / 60};
                json rows = json::array();
                for (const Knobs& k : vk) {
                    rows.push_back(run_taylor_green(ctx, status, c, k, tg, obs));
                    report(("knobs " + name).c_str(), k, rows.back());
                }
                add_ratios(rows, stam);
                mark_front(rows);
                out.push_back({{"case", name}, {"n", c.n}, {"steps", c.steps}, {"rows", rows}});
            }
            json rows = json::array();
            for (double cfl : {0.5, 1.0})
                for (Advection a : {Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc})
                    for (Backtrace b : {Backtrace::Euler, Backtrace::Rk2}) {
                        Knobs k = stam;
                        k.advection = a;
                        k.backtrace = b;
                        rows.push_back(run_disc(ctx, status, 2 * o.n, cfl, k));
                        report("knobs disc", k, rows.back());
                    }
            add_ratios(rows, stam);
            out.push_back({{"case", "disc"}, {"n", 2 * o.n}, {"rows", rows}});
            doc["cases"].push_back({{"case", "knobs"},
                                    {"what", "pressure_tolerance (warm, under a cap) and backtrace beside the defaults: the vortex and the obstacle at n, the disc at 2n"},
                                    {"runs", out}});
        }
        if (wanted(o, "layout")) {
            // Stam's, the defaults, multigrid to convergence (the floor each layout leaves), and
            // the defaults' pressure with the monotone cubic (semi-Lagrangian: its sharp choice,
            // docs/accuracy.md "Grid advection"), on both layouts.
            Knobs converged = default_knobs();
            converged.solver = Solver::Multigrid;
            converged.iterations = 8;
            Knobs cubic = default_knobs();
            cubic.advection = Advection::SemiLagrangian;
            cubic.interpolation = Interpolation::MonotoneCubic;
            Knobs reflection = default_knobs();
            reflection.split = VelocityStep::Reflection;
            Knobs reflection20 = reflection;
            reflection20.iterations = 20;
            const std::vector<Knobs> knobs = o.reflection_only ? std::vector<Knobs>{stam, default_knobs(), reflection, reflection20}
                                                               : std::vector<Knobs>{stam, default_knobs(), converged, cubic, reflection};
            Obstacle box;
            box.min = {0.5f, 0.5f};
            box.max = {1.0f, 1.0f};
            struct Sub {
                CaseSetup c;
                analytic::TaylorGreen tg;
                std::vector<Obstacle> obs;
            };
            const std::vector<Sub> subs{
                {{"vortex", "", o.n, o.steps, 1.0 / 60}, {0.5, 1.0, 1e-3}, {}},
                {{"obstacle", "", o.n, o.steps, 1.0 / 60}, {0.5, 0.5, 0.0}, {box}},
            };
            json rows = json::array();
            for (const Sub& sub : subs)
                for (const Knobs& k : knobs)
                    for (GridLayout layout : {GridLayout::Collocated, GridLayout::Mac}) {
                        double previous = 0;
                        for (int n : {o.n / 2, o.n, 2 * o.n}) {
                            json row = run_layout(ctx, status, sub.c, n, k, layout, sub.tg, sub.obs);
                            row["case"] = sub.c.name;
                            const double e = row["error"];
                            if (previous > 0) row["order"] = std::log2(previous / e);
                            previous = e;
                            std::fprintf(stderr,
                                         "accuracy layout %-8s %-10s %-48s n %4d: GPU %7.3f ms/step, error %.3e%s, div max h/|u| %.2e\n",
                                         sub.c.name.c_str(), layout_name(layout), label(k).c_str(), n,
                                         row["gpu_ms_per_step"].get<double>(), e,
                                         row.contains("order") ? (" (order " + std::to_string(row["order"].get<double>()).substr(0, 4) + ")").c_str() : "",
                                         row["div_max_h_over_u"].get<double>());
                            rows.push_back(row);
                        }
                    }
            doc["layouts"] = {{"what", "Taylor-Green vortex (1 cell, nu 1e-3) and obstacle (2 x 2 cells, the top-right a box) on the collocated and MAC layouts; dt = (1/60) N/n, steps = S n/N (CFL and time span fixed); error: relative L2 over the fluid cells (collocated) or faces (MAC); order: log2 of the error ratio to n/2; div: the layout's own discrete divergence after the last step, times h over max |u|"},
                              {"n", o.n}, {"rows", rows}};
        }
        if (ctx.validation_message_count()) throw std::runtime_error("Vulkan validation messages during the benchmark");
        if (wanted(o, "scene")) doc["default_scene"] = default_scene_cost(o);
        write_json(o.out, doc);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slosh-bench: %s\n", e.what());
        return 1;
    }
}

}  // namespace slosh::bench
