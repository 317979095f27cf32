// `slosh-bench grid`: cost of a full Stam step against grid size on the GPU and on one CPU
// core (same algorithm, float), the engine's wall-time overhead over GPU time, dispatches
// per step, and the solvers' error against cost for their iteration counts.
#include <algorithm>
#include <map>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>

#include "bench/common.hpp"
#include "bench/options.hpp"
#include "gpu/context.hpp"
#include "gpu/recorder.hpp"
#include "grid/grid_fluid.hpp"
#include "reference/grid_mac.hpp"
#include "reference/grid_multigrid.hpp"
#include "reference/grid_reference.hpp"
#include "slosh/bake.hpp"
#include "slosh/simulation.hpp"

namespace slosh::bench {

namespace {


using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The benchmark scene: N x N, 4 dye layers, viscosity, 20 diffusion and 40 pressure
// iterations, two emitters pushing the fluid round an obstacle.
SceneConfig bench_scene(int n, Solver solver) {
    SceneConfig s;
    s.name = "bench-grid-" + std::to_string(n);
    GridConfig g;
    apply_grid_preset(g, GridPreset::Stam2003);   // Stam's step, whatever the engine's defaults
    g.width = g.height = n;
    g.viscosity = 1e-4f;
    g.solver = solver;
    g.diffusion_iterations = 20;
    g.pressure_iterations = 40;
    g.layers = {{"a", {0.2f, 0.5f, 1.0f}, 1e-5f}, {"b", {1.0f, 0.6f, 0.1f}, 1e-5f},
                {"c", {0.9f, 0.8f, 0.2f}, 2e-5f}, {"d", {0.9f, 0.2f, 0.6f}, 1e-5f}};
    Obstacle o;
    o.shape = Obstacle::Shape::Circle;
    o.center = {0.5f, 0.5f};
    o.radius = 0.1f;
    g.obstacles = {o};
    Emitter e1{{0.15f, 0.5f}, 0.04f, 0, 2.0f, {3.0f, 0.5f}};
    Emitter e2{{0.5f, 0.12f}, 0.04f, 1, 2.0f, {0.0f, 3.0f}};
    g.emitters = {e1, e2};
    s.grid = g;
    s.time.dt = 1.0f / 60.0f;
    return s;
}

json bench_size(int n, const GridBenchOptions& o) {
    const SceneConfig scene = bench_scene(n, Solver::Jacobi);
    const std::unique_ptr<Simulation> sim = profiled_simulation(scene, o.device);
    Simulation& s = *sim;
    for (int k = 0; k < 3; ++k) s.advance(false);   // warm-up: pipelines, caches
    s.finish();
    const auto t0 = Clock::now();
    for (int k = 0; k < o.steps; ++k) s.advance(false);
    s.finish();
    const double wall_ms = 1e3 * seconds_since(t0) / o.steps;
    const Profile p = s.profile();
    json r;
    r["n"] = n;
    r["cells"] = n * n;
    r["wall_ms_per_step"] = wall_ms;
    r["gpu_ms_per_step"] = p.median_gpu_ms;
    r["overhead"] = p.median_gpu_ms > 0 ? wall_ms / p.median_gpu_ms - 1.0 : 0.0;
    r["dispatches_per_step"] = p.median_dispatches;
    r["device_bytes"] = s.device_bytes();
    for (const PassProfile& pp : p.passes) r["passes"][pp.name] = {{"ms", pp.median_ms}, {"dispatches", pp.median_dispatches}};
    if (s.blowup()) r["blowup"] = s.blowup()->message();

    if (o.cpu && n <= o.cpu_max_size) {
        reference::GridSolver<float> cpu(*scene.grid, scene.time.dt);
        cpu.step();   // warm-up
        const int steps = std::max(2, int(double(o.steps) * 128.0 * 128.0 / (double(n) * n)));
        const auto c0 = Clock::now();
        for (int k = 0; k < steps; ++k) cpu.step();
        r["cpu_ms_per_step"] = 1e3 * seconds_since(c0) / steps;
        r["cpu_steps"] = steps;
    }
    std::fprintf(stderr, "bench grid N=%4d: wall %8.2f ms/step, GPU %8.2f ms/step, overhead %+5.1f%%, %3.0f dispatches%s\n",
                 n, wall_ms, p.median_gpu_ms, 100.0 * r["overhead"].get<double>(), p.median_dispatches,
                 r.contains("cpu_ms_per_step")
                     ? (", CPU " + std::to_string(r["cpu_ms_per_step"].get<double>()) + " ms/step").c_str()
                     : "");
    return r;
}

// Equal work against Stam's own loop: one dye layer, 20 diffusion and 20 pressure iterations,
// Jacobi and red-black Gauss-Seidel, the bench scene otherwise. Per size and solver, seven
// rounds, each timing `steps` GPU steps (the median GPU ms of the round's steps and the wall ms
// per step) and then the one-core CPU loop (reference::GridSolver<float>, median ms of its
// steps); the ratio of each round's GPU to CPU time, the median of the rounds reported. The
// rounds are short and many because this shared machine's speed drifts within seconds: a
// ratio is only fair between times measured moments apart.
json equal_work(const GridBenchOptions& o) {
    json out = json::array();
    for (int n : o.sizes)
        for (Solver solver : {Solver::Jacobi, Solver::RedBlackGaussSeidel}) {
            SceneConfig scene = bench_scene(n, solver);
            scene.grid->layers.resize(1);
            scene.grid->emitters[1].layer = 0;   // both emitters feed the one dye
            scene.grid->diffusion_iterations = 20;
            scene.grid->pressure_iterations = 20;
            const std::unique_ptr<Simulation> sim = profiled_simulation(scene, o.device);
            reference::GridSolver<float> cpu(*scene.grid, scene.time.dt);
            for (int k = 0; k < 3; ++k) sim->advance(false);   // warm-up: pipelines, caches
            sim->finish();
            cpu.step();
            const int cpu_steps = std::max(3, std::min(o.steps, int(20.0 * 256.0 * 256.0 / (double(n) * n))));
            std::vector<double> gpu_ms, wall_ms, cpu_ms, ratio, wall_ratio;
            for (int round = 0; round < 7; ++round) {
                const int first = sim->profile().frames;
                const auto t0 = Clock::now();
                for (int k = 0; k < o.steps; ++k) sim->advance(false);
                sim->finish();
                wall_ms.push_back(1e3 * seconds_since(t0) / o.steps);
                gpu_ms.push_back(sim->profile(first).median_gpu_ms);
                std::vector<double> each;
                for (int k = 0; k < cpu_steps; ++k) {
                    const auto c0 = Clock::now();
                    cpu.step();
                    each.push_back(1e3 * seconds_since(c0));
                }

                std::sort(each.begin(), each.end());
                cpu_ms.push_back(each[each.size() / 2]);
                ratio.push_back(gpu_ms.back() / cpu_ms.back());
                wall_ratio.push_back(wall_ms.back() / cpu_ms.back());
            }
            auto median = [](std::vector<double> v) {
                std::sort(v.begin(), v.end());
                return v[v.size() / 2];
            };
            const Profile p = sim->profile();
            json row{{"n", n},
                     {"solver", solver == Solver::Jacobi ? "jacobi" : "rbgs"},
                     {"gpu_ms_per_step", median(gpu_ms)},
                     {"wall_ms_per_step", median(wall_ms)},
                     {"cpu_ms_per_step", median(cpu_ms)},
                     {"gpu_over_cpu", median(ratio)},
                     {"wall_over_cpu", median(wall_ratio)},
                     {"dispatches_per_step", p.median_dispatches},
                     {"target_1_5x_met", median(ratio) <= 1.5},
                     {"rounds", {{"gpu_ms", gpu_ms}, {"cpu_ms", cpu_ms}, {"wall_ms", wall_ms}}}};
            for (const PassProfile& pp : p.passes) row["passes"][pp.name] = {{"ms", pp.median_ms}, {"dispatches", pp.median_dispatches}};
            std::fprintf(stderr,
                         "equal work N=%4d %-6s: GPU %8.2f ms/step (wall %8.2f), CPU one core %8.2f ms/step: GPU/CPU %.2f, "
                         "wall/CPU %.2f, %3.0f dispatches\n",
                         n, row["solver"].get<std::string>().c_str(), median(gpu_ms), median(wall_ms), median(cpu_ms),
                         median(ratio), median(wall_ratio), p.median_dispatches);
            out.push_back(row);
        }
    return out;
}

// --- error against cost --------------------------------------------------------------

using reference::Plane;

// A smooth velocity field with a divergent part grad(cos(pi x) cos(pi y)) (no normal flow at
// the walls) and a rotational Taylor-Green part. A field with normal flow at the walls would
// hit the floor of Stam's collocated projection (docs/kernels.md) and hide the solver's
// convergence behind a discretisation error.
void test_velocity(const reference::Grid<double>& g, Plane<double>& u, Plane<double>& v) {
    const double pi = std::numbers::pi;
    u.assign(std::size_t(g.cells()), 0.0);
    v.assign(std::size_t(g.cells()), 0.0);
    const double L = double(g.W) * g.h;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            if (g.is_solid(i, j)) continue;
            const double x = (i - 0.5) * g.h / L, y = (j - 0.5) * g.h / L;
            u[std::size_t(g.idx(i, j))] = -pi * std::sin(pi * x) * std::cos(pi * y) + std::sin(pi * x) * std::cos(pi * y);
            v[std::size_t(g.idx(i, j))] = -pi * std::cos(pi * x) * std::sin(pi * y) - std::cos(pi * x) * std::sin(pi * y);
        }
}

double rel_l2(const std::vector<float>& gpu, std::size_t offset, const Plane<double>& ref) {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
        const double d = double(gpu[offset + k]) - ref[k];
        num += d * d;
        den += ref[k] * ref[k];
    }
    return std::sqrt(num / std::max(den, 1e-300));
}

// Runs `record` on the GPU and returns every stamp (the passes `record` opens) in ms from the
// first: one per pass and the close; with `marks`, the passes themselves.
std::vector<double> timed_stamps(gpu::Context& ctx, const std::function<void(gpu::Recorder&)>& record,
                                 const gpu::Buffer& status, std::vector<gpu::PassMark>* marks = nullptr) {
    gpu::TimestampPool pool(ctx, 256);
    std::uint32_t stamps = 0;
    ctx.run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address(), &pool);
        rec.pass("timed");
        record(rec);
        rec.finish();
        stamps = rec.timestamps_written();
        if (marks) *marks = rec.passes();
    });
    std::vector<double> ms = pool.read(stamps);
    for (double& t : ms) t *= 1e-6;
    return ms;
}

// Its GPU time in ms, first to last timestamp.
double timed_once(gpu::Context& ctx, const std::function<void(gpu::Recorder&)>& record, const gpu::Buffer& status) {
    return timed_stamps(ctx, record, status).back();
}

json tradeoff(const GridBenchOptions& o, int n) {
    json out = json::array();
    auto ctx_r = gpu::Context::create({o.device, validation_from_env()});
    if (!ctx_r) throw std::runtime_error(ctx_r.error());
    gpu::Context& ctx = **ctx_r;
    gpu::Buffer status(ctx, 16, gpu::Memory::Readback);

    for (Solver solver : {Solver::Jacobi, Solver::RedBlackGaussSeidel}) {
        SceneConfig scene = bench_scene(n, solver);
        GridConfig cfg = *scene.grid;
        cfg.obstacles.clear();   // the test field is wall-compatible only on the bare box
        const reference::Grid<double> g(cfg);
        Plane<double> u0, v0;
        test_velocity(g, u0, v0);
        Plane<double> div0(u0.size());
        reference::divergence(g, u0, v0, div0);
        const double div0_norm = reference::fluid_norm(g, div0);
        // Converged reference: red-black GS in double until the update stalls.
        Plane<double> uc = u0, vc = v0;
        reference::project(g, uc, vc, 8 * n * n / 16 + 4000, Solver::RedBlackGaussSeidel);

        // Diffusion: a sharp dye blob with a = k dt / h^2 = 4 (a stiff implicit solve).
        Plane<double> d0(u0.size(), 0.0);
        for (int j = 1; j <= g.H; ++j)
            for (int i = 1; i <= g.W; ++i)
                if (!g.is_solid(i, j)) d0[std::size_t(g.idx(i, j))] = (std::abs(i - n / 4) < n / 8 && std::abs(j - n / 3) < n / 8) ? 1.0 : 0.0;
        const double a = 4.0;
        Plane<double> dc(d0.size());
        reference::diffuse(g, reference::PlaneKind::Scalar, dc, d0, a, 4000, Solver::RedBlackGaussSeidel);

        for (int iters : {5, 10, 20, 40, 80, 160, 320, 640, 1280, 2560}) {
            cfg.pressure_iterations = iters;
            cfg.diffusion_iterations = iters;
            cfg.layers.resize(1);
            cfg.layers[0].diffusion = float(a * double(g.h) * double(g.h) / double(scene.time.dt));
            grid::GridFluid fluid(ctx, cfg, scene.time.dt, scene.render);
            std::vector<float> vel;
            for (const Plane<double>* p : {&u0, &v0})
                for (double x : *p) vel.push_back(float(x));
            fluid.upload(grid::FieldId::Velocity, vel);
            // The first run of a pipeline pays for its compilation (lavapipe compiles lazily):
            // time a second run from the same input.
            timed_once(ctx, [&](gpu::Recorder& rec) { fluid.record_project(rec, 0); }, status);
            fluid.upload(grid::FieldId::Velocity, vel);
            const double project_ms = timed_once(ctx, [&](gpu::Recorder& rec) { fluid.record_project(rec, 0); }, status);
            const std::vector<float> vp = fluid.download(grid::FieldId::Velocity);
            Plane<double> up(uc.size()), vpp(vc.size()), divp(uc.size());
            for (std::size_t k = 0; k < up.size(); ++k) {
                up[k] = vp[k];
                vpp[k] = vp[up.size() + k];
            }
            reference::divergence(g, up, vpp, divp);
            const double vel_err = 0.5 * (rel_l2(vp, 0, uc) + rel_l2(vp, uc.size(), vc));

            std::vector<float> dye(d0.begin(), d0.end());
            fluid.upload(grid::FieldId::Dye, dye);
            // The layer's diffusion was set above so that its coefficient is exactly a.
            auto diffuse = [&](gpu::Recorder& rec) { fluid.record_diffuse(rec, grid::FieldId::Dye, iters); };
            timed_once(ctx, diffuse, status);
            fluid.upload(grid::FieldId::Dye, dye);
            const double diffuse_ms = timed_once(ctx, diffuse, status);
            const double dye_err = rel_l2(fluid.download(grid::FieldId::Dye), 0, dc);

            json row;
            row["n"] = n;
            row["solver"] = solver == Solver::Jacobi ? "jacobi" : "rbgs";
            row["iterations"] = iters;
            row["project_gpu_ms"] = project_ms;
            row["divergence_left"] = reference::fluid_norm(g, divp) / div0_norm;
            row["project_error_vs_converged"] = vel_err;
            row["diffuse_gpu_ms"] = diffuse_ms;
            row["diffuse_error_vs_converged"] = dye_err;
            std::fprintf(stderr, "tradeoff N=%d %-6s it=%4d: project %7.2f ms, div left %.2e, err %.2e | diffuse %7.2f ms, err %.2e\n",
                         n, row["solver"].get<std::string>().c_str(), iters, project_ms,
                         row["divergence_left"].get<double>(), vel_err, diffuse_ms, dye_err);
            out.push_back(row);
        }
    }
    if (ctx.validation_message_count()) throw std::runtime_error("Vulkan validation messages during the benchmark");
    return out;
}

// Warm start against Stam's cold start: the benchmark scene on a 64^2 grid run for 120 steps
// at each pressure iteration count; the divergence left after the last step (h |div u| / |u|)
// against GPU ms per step. Warm start costs nothing per step, so at equal cost it is the
// accuracy difference alone.
json warm_start(const GridBenchOptions& o) {
    json out = json::array();
    for (bool warm : {false, true})
        for (int iters : {5, 10, 20, 40, 80}) {
            SceneConfig scene = bench_scene(64, Solver::Jacobi);
            scene.grid->pressure_iterations = iters;
            scene.grid->pressure_warm_start = warm;
            const std::unique_ptr<Simulation> sim = profiled_simulation(scene, o.device);
            for (int k = 0; k < 120; ++k) sim->advance(false);
            const GridSnapshot snap = sim->snapshot();
            const reference::Grid<double> g(*scene.grid);
            const Plane<double> u(snap.u.begin(), snap.u.end()), v(snap.v.begin(), snap.v.end());
            Plane<double> div(u.size());
            reference::divergence(g, u, v, div);
            const double left = double(g.h) * reference::fluid_norm(g, div) /
                                std::max(1e-300, reference::fluid_norm(g, u) + reference::fluid_norm(g, v));
            json row{{"n", 64}, {"steps", 120}, {"solver", "jacobi"}, {"warm_start", warm}, {"iterations", iters},
                     {"gpu_ms_per_step", sim->profile().median_gpu_ms}, {"divergence_left", left}};
            std::fprintf(stderr, "warm start N=64 %-4s it=%3d: GPU %6.2f ms/step, h|div u|/|u| %.3e\n", warm ? "warm" : "cold",
                         iters, row["gpu_ms_per_step"].get<double>(), left);
            out.push_back(row);
        }
    return out;
}

// test_velocity's field on the MAC faces (u(i, j) at (i h, (j - 1/2) h), v(i, j) at
// ((i - 1/2) h, j h)), the solid faces 0.
void test_faces(const reference::Grid<double>& g, Plane<double>& u, Plane<double>& v) {
    const double pi = std::numbers::pi;
    u.assign(std::size_t(g.cells()), 0.0);
    v.assign(std::size_t(g.cells()), 0.0);
    const double L = double(g.W) * g.h;
    for (int j = 1; j <= g.H; ++j)
        for (int i = 1; i <= g.W; ++i) {
            double x = i * g.h / L, y = (j - 0.5) * g.h / L;
            u[std::size_t(g.idx(i, j))] = -pi * std::sin(pi * x) * std::cos(pi * y) + std::sin(pi * x) * std::cos(pi * y);
            x = (i - 0.5) * g.h / L;
            y = j * g.h / L;
            v[std::size_t(g.idx(i, j))] = -pi * std::cos(pi * x) * std::sin(pi * y) - std::cos(pi * x) * std::sin(pi * y);
        }
    reference::mac_zero_solid_faces(g, u, v);
}

double mac_div_norm(const reference::Grid<double>& g, const Plane<double>& u, const Plane<double>& v) {
    Plane<double> d;
    reference::mac_divergence(g, u, v, d);
    return reference::fluid_norm(g, d);
}

// The MAC rows of the cold solve (grid.layout "mac", the same domain): whole projections
// (divergence, solve, gradient) from the same face field, cold: Stam's 40 Jacobi sweeps (the
// baseline of these rows), one multigrid solve of c cycles, and projections by increments (r
// rounds of c cycles, grid.pressure_refinements). The divergence left ||D u|| / ||D u0||
// (double, on the host, from the float faces), the dispatches, the median GPU ms (`runs` runs,
// --pressure-runs, after a warm-up) and the median of its ratios to the 40 Jacobi projection
// timed just before each run.
void mac_projection(gpu::Context& ctx, const gpu::Buffer& status, const GridConfig& base, int n, bool obstacles,
                    int runs, json& out) {
    GridConfig cfg = base;
    cfg.layout = GridLayout::Mac;
    const reference::Grid<double> g(cfg);
    Plane<double> u0, v0;
    test_faces(g, u0, v0);
    std::vector<float> vel;
    for (const Plane<double>* p : {&u0, &v0})
        for (double x : *p) vel.push_back(float(x));
    const double d0 = mac_div_norm(g, u0, v0);
    auto config = [&](Solver solver, int iterations, int rounds) {
        GridConfig c = cfg;
        c.solver = solver;
        c.pressure_iterations = iterations;
        c.pressure_refinements = rounds;
        c.pressure_warm_start = false;
        return c;
    };
    // The baseline, timed next to every row (the machine is shared: a ratio of neighbours
    // drifts less than one of runs a minute apart).
    grid::GridFluid jacobi(ctx, config(Solver::Jacobi, 40, 1), 1.0f / 60, {});
    auto time_project = [&](grid::GridFluid& f) {
        f.upload(grid::FieldId::Velocity, vel);
        return timed_once(ctx, [&](gpu::Recorder& rec) { f.record_project(rec, 0); }, status);
    };
    time_project(jacobi);   // pipeline compilation
    auto measure = [&](Solver solver, int iterations, int rounds) {
        grid::GridFluid fluid(ctx, config(solver, iterations, rounds), 1.0f / 60, {});
        time_project(fluid);   // pipeline compilation
        std::vector<double> ms, beside, ratio;
        for (int k = 0; k < runs; ++k) {
            beside.push_back(time_project(jacobi));
            ms.push_back(time_project(fluid));
            ratio.push_back(ms.back() / beside.back());
        }
        std::sort(ms.begin(), ms.end());
        std::sort(beside.begin(), beside.end());
        std::sort(ratio.begin(), ratio.end());
        const std::vector<float> vp = fluid.download(grid::FieldId::Velocity);
        const Plane<double> u(vp.begin(), vp.begin() + std::ptrdiff_t(u0.size())), v(vp.begin() + std::ptrdiff_t(u0.size()), vp.end());
        gpu::Recorder dry = gpu::Recorder::dry();
        fluid.record_project(dry, 0);
        const char* name = solver == Solver::Jacobi ? "jacobi" : "multigrid";
        json row{{"n", n},
                 {"domain", obstacles ? "box+circle" : "open"},
                 {"layout", "mac"},
                 {"solver", name},
                 {"iterations", iterations},
                 {"refinements", rounds},
                 {"dispatches", dry.dispatch_count()},
                 {"gpu_ms", ms[ms.size() / 2]},
                 {"jacobi40_gpu_ms", beside[beside.size() / 2]},
                 {"gpu_ms_vs_jacobi40", ratio[ratio.size() / 2]},
                 {"divergence_left", mac_div_norm(g, u, v) / d0}};
        std::fprintf(stderr,
                     "mac projection N=%4d %-10s %-9s %d x %2d: %4u dispatches, GPU %8.2f ms (x%.2f Jacobi 40 at %.2f ms), "
                     "divergence left %.3e\n",
                     n, obstacles ? "box+circle" : "open", name, rounds, iterations, dry.dispatch_count(),
                     row["gpu_ms"].get<double>(), row["gpu_ms_vs_jacobi40"].get<double>(),
                     row["jacobi40_gpu_ms"].get<double>(), row["divergence_left"].get<double>());
        out.push_back(row);
    };
    measure(Solver::Jacobi, 40, 1);
    for (int c = 1; c <= 4; ++c) measure(Solver::Multigrid, c, 1);
    for (const auto& [r, c] : {std::pair{2, 1}, std::pair{3, 1}, std::pair{4, 1}, std::pair{2, 2}, std::pair{3, 2}})
        measure(Solver::Multigrid, c, r);
}

// A cold pressure solve of a low-mode divergence (test_velocity's, open box; and the same with
// a box and a circle, where the collocated divergence is not compatible with the walls and the
// residual is the measure): the residual left (double, on the host) after Stam's 40 Jacobi
// iterations and after 1..5 multigrid V-cycles, with the dispatches and the median GPU time of
// the solve alone (3 timed runs after a warm-up); then each of 5 cold cycles timed on its own. With
// --pressure-mac the MAC projections (mac_projection) instead of the collocated solves.
json pressure_solve(const GridBenchOptions& o) {
    json out = json::array();
    auto ctx_r = gpu::Context::create({o.device, validation_from_env()});
    if (!ctx_r) throw std::runtime_error(ctx_r.error());
    gpu::Context& ctx = **ctx_r;
    gpu::Buffer status(ctx, 16, gpu::Memory::Readback);
    for (int n : o.sizes)
        for (const bool obstacles : {false, true}) {
            GridConfig cfg = *bench_scene(n, Solver::Jacobi).grid;
            cfg.layers.clear();
            cfg.viscosity = 0;
            cfg.obstacles.clear();
            if (obstacles) {
                Obstacle box;
                box.min = {0.25f, 0.20f};
                box.max = {0.42f, 0.55f};
                Obstacle c;
                c.shape = Obstacle::Shape::Circle;
                c.center = {0.68f, 0.55f};
                c.radius = 0.17f;
                cfg.obstacles = {box, c};
            }
            const reference::Grid<double> g(cfg);
            Plane<double> u0, v0, div;
            test_velocity(g, u0, v0);
            reference::divergence(g, u0, v0, div);
            const std::vector<float> divf(div.begin(), div.end());
            const reference::MultigridReference ref(g);
            const double r0 = ref.residual_norm(Plane<double>(div.size(), 0.0), div);
            double jacobi_ms = 0;
            auto measure = [&](Solver solver, int iterations, float tolerance) {
                GridConfig c = cfg;
                c.solver = solver;
                c.pressure_tolerance = tolerance;
                grid::GridFluid fluid(ctx, c, 1.0f / 60, {});
                fluid.upload(grid::FieldId::Divergence, divf);
                auto solve = [&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, iterations, true); };
                timed_once(ctx, solve, status);   // pipeline compilation
                std::vector<double> ms;
                for (int k = 0; k < 3; ++k) ms.push_back(timed_once(ctx, solve, status));
                std::sort(ms.begin(), ms.end());
                const std::vector<float> p = fluid.download(grid::FieldId::Pressure);
                gpu::Recorder dry = gpu::Recorder::dry();
                dry.pass("pressure");
                fluid.record_pressure_solve(dry, iterations, true);
                if (solver == Solver::Jacobi) jacobi_ms = ms[1];
                const int used = tolerance > 0 ? fluid.pressure_stop(0).used : iterations;
                json row{{"n", n},
                         {"domain", obstacles ? "box+circle" : "open"},
                         {"solver", solver == Solver::Jacobi ? "jacobi" : solver == Solver::Multigrid ? "multigrid" : "rbgs"},
                         {"iterations", iterations},
                         {"tolerance", tolerance},
                         {"used", used},
                         {"dispatches", dry.dispatch_count()},
                         {"gpu_ms", ms[1]},
                         {"gpu_ms_vs_jacobi40", jacobi_ms > 0 ? ms[1] / jacobi_ms : 0.0},
                         {"residual_left", ref.residual_norm(Plane<double>(p.begin(), p.end()), div) / r0}};
                std::fprintf(stderr,
                             "pressure N=%4d %-10s %-9s it=%2d tol=%.0e used %2d: %4u dispatches, GPU %8.2f ms (x%.2f Jacobi 40), "
                             "residual left %.3e\n",
                             n, obstacles ? "box+circle" : "open", row["solver"].get<std::string>().c_str(), iterations,
                             double(tolerance), used, dry.dispatch_count(), ms[1], row["gpu_ms_vs_jacobi40"].get<double>(),
                             row["residual_left"].get<double>());
                out.push_back(row);
            };
            if (!o.pressure_mac) {
                measure(Solver::Jacobi, 40, 0);
                measure(Solver::RedBlackGaussSeidel, 20, 0);
                for (int k = 1; k <= 5; ++k) measure(Solver::Multigrid, k, 0);
                measure(Solver::Multigrid, 10, 1e-3f);   // the residual stop, cap 10
            }
            {
                // Each of 5 cold V-cycles timed on its own (a pass per cycle): what a later cycle costs.
                GridConfig c = cfg;
                c.solver = Solver::Multigrid;
                grid::GridFluid fluid(ctx, c, 1.0f / 60, {});
                fluid.upload(grid::FieldId::Divergence, divf);
                auto cycles = [&](gpu::Recorder& rec) {
                    for (int k = 0; k < 5; ++k) {
                        rec.pass("cycle");
                        fluid.record_pressure_solve(rec, 1, k == 0);
                    }
                };
                timed_stamps(ctx, cycles, status);
                std::vector<std::vector<double>> per(5);
                for (int run = 0; run < o.pressure_runs; ++run) {
                    const std::vector<double> t = timed_stamps(ctx, cycles, status);
                    for (int k = 0; k < 5; ++k) per[std::size_t(k)].push_back(t[std::size_t(k) + 2] - t[std::size_t(k) + 1]);
                }
                json row{{"n", n}, {"domain", obstacles ? "box+circle" : "open"}, {"solver", "multigrid"}, {"per_cycle_gpu_ms", json::array()}};
                std::fprintf(stderr, "pressure N=%4d %-10s multigrid per cycle GPU ms:", n, obstacles ? "box+circle" : "open");
                for (auto& m : per) {
                    std::sort(m.begin(), m.end());
                    row["per_cycle_gpu_ms"].push_back(m[m.size() / 2]);
                    std::fprintf(stderr, " %.2f", m[m.size() / 2]);
                }
                std::fprintf(stderr, "\n");
                out.push_back(row);
            }
            if (o.pressure_profile) {
                // One cold V-cycle with every dispatch its own timestamped pass (medians of
                // --pressure-runs after a warm-up), summed by pass kind: where a cycle's time goes.
                GridConfig c = cfg;
                c.solver = Solver::Multigrid;
                grid::GridFluid fluid(ctx, c, 1.0f / 60, {});
                fluid.upload(grid::FieldId::Divergence, divf);
                fluid.multigrid()->profile_dispatches(true);
                std::map<std::string, std::vector<double>> acc;
                std::map<std::string, int> cnt;
                for (int run = 0; run < 1 + o.pressure_runs; ++run) {
                    std::vector<gpu::PassMark> marks;
                    const std::vector<double> t = timed_stamps(
                        ctx, [&](gpu::Recorder& rec) { fluid.record_pressure_solve(rec, 1, true); }, status, &marks);
                    if (run == 0) continue;   // pipeline compilation
                    std::map<std::string, double> sum;
                    cnt.clear();
                    for (std::size_t k = 0; k + 1 < t.size() && k < marks.size(); ++k) {
                        sum[std::string(marks[k].name)] += t[k + 1] - t[k];
                        cnt[std::string(marks[k].name)] += int(marks[k].dispatches);
                    }
                    for (auto& [k, v] : sum) acc[k].push_back(v);
                }
                acc.erase("timed");   // the recorder's opening pass: nothing of the cycle
                double total = 0;
                for (auto& [k, v] : acc) {
                    std::sort(v.begin(), v.end());
                    total += v[v.size() / 2];
                }
                json row{{"n", n}, {"domain", obstacles ? "box+circle" : "open"}, {"solver", "multigrid"},
                         {"profile_total_gpu_ms", total}, {"profile", json::array()}};
                for (auto& [k, v] : acc) {
                    const double ms = v[v.size() / 2];
                    std::fprintf(stderr, "mgprof N=%d %s %s: %d dispatches, %.2f ms (%.0f %%)\n", n,
                                 obstacles ? "box+circle" : "open", k.c_str(), cnt[k], ms, 100 * ms / total);
                    row["profile"].push_back({{"pass", k}, {"dispatches", cnt[k]}, {"gpu_ms", ms}});
                }
                std::fprintf(stderr, "mgprof N=%d total %.2f ms\n", n, total);
                out.push_back(row);
            }
            if (o.pressure_mac) mac_projection(ctx, status, cfg, n, obstacles, o.pressure_runs, out);
        }
    if (ctx.validation_message_count()) throw std::runtime_error("Vulkan validation messages during the benchmark");
    return out;
}


// The advection knobs (grid.advection x grid.interpolation x layers[].conserve, and
// grid.backtrace without conserve) on Zalesak's
// slotted disc (radius 0.15 m at (0.5, 0.75), a 0.05 m slot up to y = 0.85) turned once round by
// a rigid rotation (omega = 2 pi rad/s) on n^2 cells, at CFL 0.5 and 1 measured at r = 0.5 m:
// the dye lost, the L1 error against the exact (initial) shape, the smeared band, the slot's
// fill, the dye centroid's radial drift in cells (the back-trace's error), against the dispatches and the median GPU ms of one advection (5 timed runs of 20
// advections after a warm-up), and that time's ratio to Stam's scheme in the same run.
json advection(const GridBenchOptions& o, int n) {
    json out = json::array();
    auto ctx_r = gpu::Context::create({o.device, validation_from_env()});
    if (!ctx_r) throw std::runtime_error(ctx_r.error());
    gpu::Context& ctx = **ctx_r;
    gpu::Buffer status(ctx, 16, gpu::Memory::Readback);
    const double pi = std::numbers::pi, omega = 2 * pi, h = 1.0 / n;
    GridConfig base;
    base.width = base.height = n;
    Emitter force;   // never starts: the velocity field exists, nothing is added
    force.position = {0.5f, 0.5f};
    force.radius = 0.01f;
    force.force = {1.0f, 0.0f};
    force.start = 1e6f;
    base.emitters = {force};
    base.layers = {{"a", {1, 1, 1}, 0.0f}};
    const reference::Grid<double> g(base);
    Plane<double> u(std::size_t(g.cells()), 0.0), v = u, phi0 = u;
    for (int j = 1; j <= n; ++j)
        for (int i = 1; i <= n; ++i) {
            const auto c = std::size_t(g.idx(i, j));
            const double x = (i - 0.5) * h, y = (j - 0.5) * h;
            u[c] = -omega * (y - 0.5);
            v[c] = omega * (x - 0.5);
            const double dx = x - 0.5, dy = y - 0.75;
            phi0[c] = (dx * dx + dy * dy <= 0.15 * 0.15 && !(std::abs(x - 0.5) <= 0.025 && y <= 0.85)) ? 1.0 : 0.0;
        }
    std::vector<float> vel;
    for (const Plane<double>* p : {&u, &v})
        for (double x : *p) vel.push_back(float(x));
    const std::vector<float> dye0(phi0.begin(), phi0.end());
    const double m0 = reference::fluid_sum(g, phi0);
    const char* schemes[] = {"semi_lagrangian", "maccormack", "bfecc"};
    const char* interps[] = {"linear", "monotone_cubic"};
    // The PNG strip's panels after the exact shape: (CFL, scheme, interpolant), no conserve.
    struct Panel {
        double cfl;
        Advection a;
        Interpolation i;
    };
    const std::vector<Panel> panels{{0.5, Advection::SemiLagrangian, Interpolation::Linear},
                                    {0.5, Advection::MacCormack, Interpolation::Linear},
                                    {0.5, Advection::Bfecc, Interpolation::Linear},
                                    {0.5, Advection::MacCormack, Interpolation::MonotoneCubic},
                                    {1.0, Advection::SemiLagrangian, Interpolation::MonotoneCubic}};
    std::vector<std::vector<float>> shown(panels.size() + 1);
    shown[0] = dye0;
    for (double cfl : {0.5, 1.0}) {
        const int steps = int(std::ceil(omega * 0.5 / (cfl * h)));
        const double dt = 1.0 / steps;
        double stam_ms = 0;
        for (Advection a : {Advection::SemiLagrangian, Advection::MacCormack, Advection::Bfecc})
            for (Interpolation in : {Interpolation::Linear, Interpolation::MonotoneCubic})
                for (int variant = 0; variant < 3; ++variant) {
                    const bool conserve = variant == 1;
                    const Backtrace bt = variant == 2 ? Backtrace::Rk2 : Backtrace::Euler;
                    GridConfig cfg = base;
                    cfg.advection = a;
                    cfg.interpolation = in;
                    cfg.backtrace = bt;
                    cfg.layers[0].conserve = conserve;
                    grid::GridFluid fluid(ctx, cfg, float(dt), {});
                    fluid.upload(grid::FieldId::Velocity, vel);
                    // Cost: 20 advections, timed 5 times after a warm-up (pipeline compilation).
                    auto twenty = [&](gpu::Recorder& rec) {
                        for (int k = 0; k < 20; ++k) fluid.record_advect(rec, grid::FieldId::Dye);
                    };
                    fluid.upload(grid::FieldId::Dye, dye0);
                    timed_once(ctx, twenty, status);
                    std::vector<double> ms;
                    for (int k = 0; k < 5; ++k) ms.push_back(timed_once(ctx, twenty, status) / 20);
                    std::sort(ms.begin(), ms.end());
                    gpu::Recorder dry = gpu::Recorder::dry();
                    dry.pass("advect_dye");
                    fluid.record_advect(dry, grid::FieldId::Dye);
                    // Error: one full turn from the exact shape.
                    fluid.upload(grid::FieldId::Dye, dye0);
                    ctx.run_now([&](VkCommandBuffer cmd) {
                        gpu::Recorder rec(cmd, status.address());
                        rec.pass("advect_dye");
                        for (int k = 0; k < steps; ++k) fluid.record_advect(rec, grid::FieldId::Dye);
                    });
                    const std::vector<float> phi = fluid.download(grid::FieldId::Dye);
                    for (std::size_t k = 0; k < panels.size(); ++k)
                        if (variant == 0 && panels[k].cfl == cfl && panels[k].a == a && panels[k].i == in) shown[k + 1] = phi;
                    double m = 0, err = 0, slot = 0, disc = 0, lo = INFINITY, hi = -INFINITY, mx = 0, my = 0, m0x = 0, m0y = 0;
                    int band = 0, slot_cells = 0, disc_cells = 0;
                    for (int j = 1; j <= n; ++j)
                        for (int i = 1; i <= n; ++i) {
                            const auto c = std::size_t(g.idx(i, j));
                            const double x = (i - 0.5) * h, y = (j - 0.5) * h, p = double(phi[c]);
                            m += p;
                            mx += p * x;
                            my += p * y;
                            m0x += phi0[c] * x;
                            m0y += phi0[c] * y;
                            err += std::abs(p - phi0[c]);
                            band += p > 0.05 && p < 0.95;
                            lo = std::min(lo, p);
                            hi = std::max(hi, p);
                            if (std::abs(x - 0.5) <= 0.025 - h && y >= 0.62 && y <= 0.85 - h) {
                                slot += p;
                                ++slot_cells;
                            }
                            if (std::hypot(x - 0.5, y - 0.75) <= 0.15 - 3 * h && (std::abs(x - 0.5) >= 0.025 + 3 * h || y >= 0.85 + 3 * h)) {
                                disc += p;
                                ++disc_cells;
                            }
                        }
                    // The slot's inner cells against the disc's inner cells: 0 exact, 1 filled in.
                    const double fill = (slot / std::max(1, slot_cells)) / std::max(1e-12, disc / std::max(1, disc_cells));
                    const double gpu_ms = ms[2];
                    if (a == Advection::SemiLagrangian && in == Interpolation::Linear && variant == 0) stam_ms = gpu_ms;
                    const double drift =
                        (std::hypot(mx / m - 0.5, my / m - 0.5) - std::hypot(m0x / m0 - 0.5, m0y / m0 - 0.5)) / h;
                    json row{{"n", n},
                             {"cfl", cfl},
                             {"steps", steps},
                             {"advection", schemes[int(a)]},
                             {"interpolation", interps[int(in)]},
                             {"conserve", conserve},
                             {"backtrace", bt == Backtrace::Rk2 ? "rk2" : "euler"},
                             {"radius_drift_cells", drift},
                             {"dispatches_per_step", dry.dispatch_count()},
                             {"gpu_ms_per_step", gpu_ms},
                             {"gpu_ms_vs_stam", stam_ms > 0 ? gpu_ms / stam_ms : 1.0},
                             {"dye_loss", (m0 - m) / m0},
                             {"l1_error", err / m0},
                             {"band_cells", band},
                             {"slot_fill", fill},
                             {"min", lo},
                             {"max", hi}};
                    std::fprintf(stderr,
                                 "advection N=%d CFL %.1f %-15s %-14s %-8s: %u dispatches, GPU %6.3f ms (x%.2f), loss %+7.3f%%, "
                                 "L1 %.4f, band %4d, slot %.3f, drift %+.3f cells, range [%.3f, %.3f]\n",
                                 n, cfl, schemes[int(a)], interps[int(in)], variant == 1 ? "conserve" : variant == 2 ? "rk2" : "",
                                 dry.dispatch_count(), gpu_ms, row["gpu_ms_vs_stam"].get<double>(), 100 * (m0 - m) / m0,
                                 err / m0, band, fill, drift, lo, hi);
                    out.push_back(row);
                }
    }
    if (ctx.validation_message_count()) throw std::runtime_error("Vulkan validation messages during the benchmark");
    if (!o.advection_png.empty()) {
        // The disc's neighbourhood (x in [0.25, 0.75], y in [0.48, 0.98] m), 3 px a cell, grey
        // = dye clamped to [0, 1], a grey bar between panels.
        const int i0 = n / 4, i1 = 3 * n / 4, j0 = int(0.48 * n), j1 = int(0.98 * n), s = 3, gap = 6;
        const int pw = (i1 - i0 + 1) * s;
        Image img;
        img.width = int(shown.size()) * (pw + gap);
        img.height = (j1 - j0 + 1) * s;
        img.rgba.assign(std::size_t(img.width) * std::size_t(img.height) * 4, 160);
        for (std::size_t k = 0; k < shown.size(); ++k)
            for (int y = 0; y < img.height; ++y)
                for (int x = 0; x < pw; ++x) {
                    const int i = i0 + x / s, j = j1 - y / s;
                    const float value = shown[k].empty() ? 0.0f : shown[k][std::size_t(g.idx(i, j))];
                    const auto byte = std::uint8_t(std::lround(255.0 * std::clamp(double(value), 0.0, 1.0)));
                    std::uint8_t* p = &img.rgba[(std::size_t(y) * std::size_t(img.width) + std::size_t(int(k) * (pw + gap) + x)) * 4];
                    p[0] = p[1] = p[2] = byte;
                    p[3] = 255;
                }
        const Result<bool> w = write_png(o.advection_png, img);
        if (!w) throw std::runtime_error(w.error());
    }
    return out;
}

}  // namespace

int run_grid_bench(const GridBenchOptions& o) {
    if (!output_file_free(o.out, o.overwrite)) return 1;
    if (!o.advection_png.empty() && !output_file_free(o.advection_png, o.overwrite)) return 1;
    for (int n : o.sizes)
        if (n < 8 || n > kMaxGridSide) {
            std::fprintf(stderr, "slosh-bench: --sizes: %d is out of range; allowed: 8..%d\n", n, kMaxGridSide);
            return 1;
        }
    try {
        json doc = device_stamp(o.device);
        doc["steps"] = o.steps;
        doc["config"] = "4 dye layers, viscosity, Jacobi, 20 diffusion + 40 pressure iterations, dt 1/60";
        if (o.advection_only) {
            doc["config"] = "a slotted disc turned once round by a rigid rotation, dye advection only";
            doc["advection"] = advection(o, *std::min_element(o.sizes.begin(), o.sizes.end()));
            write_json(o.out, doc);
            return 0;
        }
        if (o.equal_work_only) {
            doc["config"] = "1 dye layer, viscosity, 20 diffusion + 20 pressure iterations, dt 1/60";
            doc["equal_work"] = equal_work(o);
            write_json(o.out, doc);
            return 0;
        }
        if (o.pressure_only) {
            doc["pressure_solve"] = pressure_solve(o);
            write_json(o.out, doc);
            return 0;
        }
        for (int n : o.sizes) doc["sizes"].push_back(bench_size(n, o));
        doc["tradeoff"] = tradeoff(o, std::min(64, *std::min_element(o.sizes.begin(), o.sizes.end())));
        doc["equal_work"] = equal_work(o);
        doc["warm_start"] = warm_start(o);
        doc["pressure_solve"] = pressure_solve(o);
        doc["advection"] = advection(o, 128);
        write_json(o.out, doc);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slosh-bench: %s\n", e.what());
        return 1;
    }
}

}  // namespace slosh::bench
