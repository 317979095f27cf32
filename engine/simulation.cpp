#include "slosh/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "frame/memory.hpp"
#include "frame/pipeline.hpp"
#include "frame/system.hpp"
#include "geometry/solid_mask.hpp"
#include "gpu/context.hpp"
#include "grid/grid_fluid.hpp"
#include "interact/player_system.hpp"
#include "render/params.hpp"
#include "sph/particle_fluid.hpp"
#include "sph/time_step.hpp"
#include "slosh/output.hpp"
#include "stats/frame_stats.hpp"

namespace slosh {

namespace frame {

namespace {

std::string gib(double bytes) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
    return text;
}

}  // namespace

std::optional<std::string> memory_refusal(const MemoryNeed& need, const std::string& label, const DeviceInfo& device) {
    const std::size_t have = device.device_local_bytes;
    if (have && double(need.bytes) > need.budget * double(have))
        return label + ": " + need.key + ": " + need.value + " needs " + gib(double(need.bytes)) +
               " of device memory; allowed: " + need.budget_text + " of " + device.name + "'s " + gib(double(have));
    const std::uint64_t most = device.max_allocation_bytes;
    if (most && need.largest > most)
        return label + ": " + need.key + ": " + need.value + " needs a single buffer of " + gib(double(need.largest)) +
               "; allowed: at most " + gib(double(most)) + " per allocation on " + device.name +
               " (maxMemoryAllocationSize)";
    const std::uint64_t texels = device.max_texel_buffer_elements;
    if (texels && need.largest_texel_bytes / 4 > texels)
        return label + ": " + need.key + ": " + need.value + " needs a texel buffer of " +
               std::to_string(need.largest_texel_bytes / 4) + " texels for the solver passes; allowed: at most " +
               std::to_string(texels) + " on " + device.name + " (maxTexelBufferElements)";
    return std::nullopt;
}

}  // namespace frame

namespace {

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", v);
    return text;
}

}  // namespace

std::string Blowup::message() const {
    const std::string where = " at step " + std::to_string(step) + " (frame " + std::to_string(frame) + ")";
    if (kind == Kind::Cfl)
        return "numerical blow-up: pass '" + pass + "' moved " + std::to_string(values) +
               " particle(s) more than the kernel radius h in one substep" + where +
               ": the time step is unstable for these speeds; lower particles.cfl or particles.courant, or raise "
               "particles.substeps";
    auto number = [](double v) {
        char b[32];
        std::snprintf(b, sizeof(b), "%.4g", v);
        return std::string(b);
    };
    if (kind == Kind::Neighbours)
        return "numerical blow-up: pass '" + pass + "' found more than " + std::to_string(sph::kMaxNeighbours) +
               " neighbours for " + std::to_string(values) + " particle(s)" + where +
               ": the fluid is compressed far beyond its rest density; lower particles.courant or raise "
               "particles.iterations or particles.substeps";
    if (kind == Kind::Energy)
        return "numerical blow-up: pass '" + pass + "' measured a mechanical energy of " + number(value) +
               " J/m, above its bound " + number(bound) +
               " J/m (particles.energy_margin x what the scene started with and its sources added)" + where +
               ": the fluid gained energy nothing supplied; lower particles.courant or a hose's rate, or raise "
               "particles.iterations or particles.substeps";
    if (kind == Kind::Speed)
        return "numerical blow-up: pass '" + pass + "' measured a peak speed of " + number(value) +
               " m/s, above its bound " + number(bound) +
               " m/s (particles.speed_margin x sqrt(v_source^2 + 2 g H_domain))" + where +
               ": particles were flung faster than the sources and gravity can make them; lower particles.courant "
               "or a hose's rate, or raise particles.iterations or particles.substeps";
    return "numerical blow-up: pass '" + pass + "' wrote " + std::to_string(values) + " non-finite value(s)" + where +
           "; reduce time.dt or the forces, or raise the solver iterations";
}

struct Simulation::Impl {
    SceneConfig scene;
    SimulationOptions options;
    std::unique_ptr<gpu::Context> ctx;
    std::vector<std::unique_ptr<frame::System>> systems;   // in step order
    grid::GridFluid* grid = nullptr;                      // typed views of two of them
    sph::ParticleFluid* particles = nullptr;
    interact::PlayerSystem* player = nullptr;
    stats::FrameStatsSystem* stats = nullptr;             // with options.frame_stats
    std::unique_ptr<frame::Pipeline> pipeline;            // destroyed first: waits for the GPU
};

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;

namespace {

// Why `values` cannot be grid plane `what`, or nothing (sizes and finiteness; the field itself
// is the caller's).
std::optional<std::string> plane_problem(const GridConfig& g, std::span<const float> values) {
    const std::size_t cells = std::size_t(g.width + 2) * std::size_t(g.height + 2);
    if (values.size() != cells)
        return std::to_string(values.size()) + " values; allowed: (W+2)*(H+2) = " + std::to_string(cells) +
               " (size [" + std::to_string(g.width) + ", " + std::to_string(g.height) + "] plus the border ring)";
    for (std::size_t k = 0; k < values.size(); ++k)
        if (!std::isfinite(values[k]))
            return "a non-finite value at row " + std::to_string(k / std::size_t(g.width + 2)) + ", column " +
                   std::to_string(k % std::size_t(g.width + 2)) + "; allowed: finite values";
    return std::nullopt;
}

// Writes one plane of the grid (solid cells 0); the caller checked `values`.
void write_plane(grid::GridFluid& g, GridField field, int layer, std::span<const float> values,
                 const std::vector<std::uint8_t>& mask) {
    const grid::FieldId id = field == GridField::Dye ? grid::FieldId::Dye : grid::FieldId::Velocity;
    const int plane = field == GridField::Dye ? layer : field == GridField::V ? 1 : 0;
    std::vector<float> all = g.download(id);
    const std::size_t n = std::size_t(g.cells());
    for (std::size_t k = 0; k < n; ++k) all[std::size_t(plane) * n + k] = mask[k] ? 0.0f : values[k];
    g.upload(id, all);
}

}  // namespace

Result<std::unique_ptr<Simulation>> Simulation::create(const SceneConfig& scene, const SimulationOptions& options) {
    using R = Result<std::unique_ptr<Simulation>>;
    auto ctx = gpu::Context::create({options.device, options.validation});
    if (!ctx) return R(ctx.failure_info());
    auto impl = std::make_unique<Impl>();
    impl->scene = scene;
    impl->options = options;
    impl->ctx = std::move(ctx.value());
    gpu::Context& c = *impl->ctx;

    // The scene's rules (docs/scenes.md), for a config built in code as for a file.
    if (auto valid = validate(scene); !valid) return R(valid.failure_info());
    const std::string label = scene_label(scene);

    // What each system sees: the world's obstacles, then its own.
    std::optional<GridConfig> grid_cfg = scene.grid;
    std::optional<ParticleConfig> particle_cfg = scene.particles;
    glm::vec2 domain{0.0f};
    if (grid_cfg) grid_cfg->obstacles.insert(grid_cfg->obstacles.begin(), scene.obstacles.begin(), scene.obstacles.end());
    if (particle_cfg) {
        particle_cfg->obstacles.insert(particle_cfg->obstacles.begin(), scene.obstacles.begin(), scene.obstacles.end());
        particle_cfg->domain = domain = particle_domain(scene);
    }

    // The sponge is a kinematic box of the particle system, after every other obstacle.
    std::size_t sponge_obstacle = 0;
    if (scene.player && particle_cfg) {
        particle_cfg->obstacles.push_back(interact::PlayerSystem::start_box(*scene.player));
        sponge_obstacle = particle_cfg->obstacles.size() - 1;
    }

    // Every system's memory rule is checked before any system allocates anything.
    if (particle_cfg) {
        const std::uint64_t cells = sph::ParticleFluid::neighbour_cells_needed(*particle_cfg, domain);
        if (cells > std::uint64_t(kMaxNeighbourCells))   // validate() refuses it first; kept as the engine's own guard
            return R::failure(ErrorKind::BadScene,
                              label + ": particles.h: " + number(particle_cfg->h) + " m over a " + number(domain.x) +
                                  " x " + number(domain.y) + " m domain needs " + std::to_string(cells) +
                                  " neighbour-grid cells; allowed: at most " + std::to_string(kMaxNeighbourCells) +
                                  " (a larger h or a smaller domain)");
    }
    std::vector<frame::MemoryNeed> needs;
    if (grid_cfg) needs.push_back(grid::GridFluid::memory_need(*grid_cfg));
    if (particle_cfg) needs.push_back(sph::ParticleFluid::memory_need(*particle_cfg, domain));
    for (const frame::MemoryNeed& need : needs)
        if (auto refusal = frame::memory_refusal(need, label, c.info())) return R::failure(ErrorKind::OutOfMemory, *refusal);

    if (grid_cfg) {
        auto g = std::make_unique<grid::GridFluid>(c, *grid_cfg, scene.time.dt, scene.render);
        // Initial planes from .npy files (docs/scenes.md "Initial fields").
        std::vector<std::tuple<std::string, std::string, GridField, int>> initial;
        if (!grid_cfg->initial_u.empty()) initial.emplace_back("grid.initial_u", grid_cfg->initial_u, GridField::U, 0);
        if (!grid_cfg->initial_v.empty()) initial.emplace_back("grid.initial_v", grid_cfg->initial_v, GridField::V, 0);
        for (std::size_t l = 0; l < grid_cfg->layers.size(); ++l)
            if (!grid_cfg->layers[l].initial.empty())
                initial.emplace_back("grid.layers[" + std::to_string(l) + "].initial", grid_cfg->layers[l].initial,
                                     GridField::Dye, int(l));
        const std::vector<std::uint8_t> mask = geometry::solid_mask(*grid_cfg);
        for (const auto& [key, file, field, layer] : initial) {
            std::filesystem::path path(file);
            if (path.is_relative() && !scene.source.empty()) path = std::filesystem::path(scene.source).parent_path() / path;
            auto array = read_npy(path);
            if (!array) return R::failure(ErrorKind::BadScene, label + ": " + key + ": " + array.error());
            const std::vector<std::size_t> want{std::size_t(grid_cfg->height + 2), std::size_t(grid_cfg->width + 2)};
            if (array.value().shape != want) {
                std::string got;
                for (std::size_t d : array.value().shape) got += (got.empty() ? "" : ", ") + std::to_string(d);
                return R::failure(ErrorKind::BadScene,
                                  label + ": " + key + ": " + path.string() + ": shape (" + got + "); allowed: (H+2, W+2) = (" +
                                      std::to_string(want[0]) + ", " + std::to_string(want[1]) + ") (size [" +
                                      std::to_string(grid_cfg->width) + ", " + std::to_string(grid_cfg->height) +
                                      "] plus the border ring, as --dump writes it)");
            }
            if (auto problem = plane_problem(*grid_cfg, array.value().data))
                return R::failure(ErrorKind::BadScene, label + ": " + key + ": " + path.string() + ": " + *problem);
            write_plane(*g, field, layer, array.value().data, mask);
        }
        impl->grid = g.get();
        impl->systems.push_back(std::move(g));
    }
    if (particle_cfg) {
        auto p = std::make_unique<sph::ParticleFluid>(c, *particle_cfg, domain, scene.render);
        // The sponge draws itself (PlayerSystem): not as an obstacle, nor in the obstacle layer.
        if (scene.player) p->set_drawn_obstacles(sponge_obstacle);
        impl->particles = p.get();
        impl->systems.push_back(std::move(p));
    }
    if (scene.player) {
        // First in the frame: its imports are applied by the fluids' steps of the same frame.
        auto pl = std::make_unique<interact::PlayerSystem>(c, scene, *scene.player, impl->grid, impl->particles,
                                                           sponge_obstacle);
        impl->player = pl.get();
        impl->systems.insert(impl->systems.begin(), std::move(pl));
    }

    // The statistics observe the end state of every solver: they come last.
    if (options.frame_stats) {
        auto s = std::make_unique<stats::FrameStatsSystem>(c, impl->grid, impl->particles);
        impl->stats = s.get();
        impl->systems.push_back(std::move(s));
    }

    frame::PipelineOptions po;
    po.steps_per_frame = scene.time.steps_per_frame;
    po.dt = double(scene.time.dt);
    po.width = options.render_width > 0 ? options.render_width : scene.render.width;
    po.height = options.render_height > 0 ? options.render_height : scene.render.height;
    po.background = options.transparent ? 0u : render::packed_background(scene.render);
    po.profile = options.profile;
    po.style = (options.transparent ? render::kTransparent : 0u) |
               (options.obstacles == ObstacleDrawing::Draw ? 0u : render::kNoObstacles);
    po.obstacle_layer = options.obstacles == ObstacleDrawing::Layer;
    std::vector<frame::System*> systems;
    for (auto& s : impl->systems) systems.push_back(s.get());
    impl->pipeline = std::make_unique<frame::Pipeline>(c, std::move(systems), po);
    return R(std::unique_ptr<Simulation>(new Simulation(std::move(impl))));
}

bool Simulation::advance(bool render) { return impl_->pipeline->advance(render); }
std::optional<Image> Simulation::take_image(bool wait) { return impl_->pipeline->take_image(wait); }
void Simulation::finish() { impl_->pipeline->finish(); }

const std::optional<Blowup>& Simulation::blowup() const { return impl_->pipeline->blowup(); }
int Simulation::frames_submitted() const { return impl_->pipeline->frames(); }
double Simulation::time() const { return impl_->pipeline->time(); }
void Simulation::set_time_refinement(int halvings) {
    impl_->pipeline->set_refinement(std::clamp(halvings, 0, kMaxTimeRefinement));
}
int Simulation::time_refinement() const { return impl_->pipeline->refinement(); }
std::uint32_t Simulation::dispatches_per_step() const {
    return impl_->pipeline->last_dispatches() / std::uint32_t(std::max(1, impl_->pipeline->steps_per_frame()));
}
std::vector<std::string> Simulation::step_passes() const { return impl_->pipeline->step_passes(); }
Profile Simulation::profile(int since) const { return impl_->pipeline->profile(since); }

GridSnapshot Simulation::snapshot() {
    finish();
    GridSnapshot s;
    if (!impl_->grid) return s;
    grid::GridFluid& g = *impl_->grid;
    s.width = g.config().width;
    s.height = g.config().height;
    const auto n = std::size_t(g.cells());
    if (g.has_velocity()) {
        const std::vector<float> vel = g.download(grid::FieldId::Velocity);
        s.u.assign(vel.begin(), vel.begin() + std::ptrdiff_t(n));
        s.v.assign(vel.begin() + std::ptrdiff_t(n), vel.end());
        s.pressure = g.download(grid::FieldId::Pressure);
    }
    const std::vector<float> dye = g.download(grid::FieldId::Dye);
    for (int l = 0; l < g.layers(); ++l)
        s.dye.emplace_back(dye.begin() + std::ptrdiff_t(n * std::size_t(l)), dye.begin() + std::ptrdiff_t(n * std::size_t(l + 1)));
    return s;
}

std::vector<float> Simulation::grid_field(GridField field, int layer) {
    grid::GridFluid* g = impl_->grid;
    if (!g) return {};
    if (field == GridField::Dye ? (layer < 0 || layer >= g->layers()) : !g->has_velocity()) return {};
    finish();
    const std::vector<float> all = g->download(field == GridField::Dye ? grid::FieldId::Dye : grid::FieldId::Velocity);
    const std::size_t n = std::size_t(g->cells());
    const std::size_t plane = field == GridField::Dye ? std::size_t(layer) : field == GridField::V ? 1 : 0;
    return {all.begin() + std::ptrdiff_t(plane * n), all.begin() + std::ptrdiff_t((plane + 1) * n)};
}

Result<bool> Simulation::set_grid_field(GridField field, int layer, std::span<const float> values) {
    using R = Result<bool>;
    const char* name = field == GridField::U ? "u" : field == GridField::V ? "v" : "dye";
    grid::GridFluid* g = impl_->grid;
    if (!g) return R::failure(ErrorKind::BadArgument, std::string("set_grid_field: ") + name + ": the scene has no grid");
    if (field == GridField::Dye && (layer < 0 || layer >= g->layers()))
        return R::failure(ErrorKind::BadArgument, "set_grid_field: dye layer " + std::to_string(layer) +
                                                      "; allowed: 0.." + std::to_string(g->layers() - 1) +
                                                      (g->layers() == 0 ? " (the grid has no dye layers)" : ""));
    if (field != GridField::Dye && !g->has_velocity())
        return R::failure(ErrorKind::BadArgument,
                          std::string("set_grid_field: ") + name +
                              ": the grid has no velocity field; allowed: a scene whose grid can move (an emitter "
                              "or splat with a force or velocity, or grid.initial_u / initial_v)");
    if (auto problem = plane_problem(g->config(), values))
        return R::failure(ErrorKind::BadArgument, std::string("set_grid_field: ") + name + ": " + *problem);
    finish();
    write_plane(*g, field, layer, values, geometry::solid_mask(g->config()));
    return true;
}

ParticleSnapshot Simulation::particle_snapshot() {
    finish();
    ParticleSnapshot s;
    if (!impl_->particles) return s;
    const sph::ParticleData d = impl_->particles->download();
    const std::vector<std::uint32_t> ids = impl_->particles->download_ids();
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        if (d.m[i] <= 0) continue;
        s.rows.insert(s.rows.end(), {d.x[i].x, d.x[i].y, d.v[i].x, d.v[i].y, d.m[i], float(d.fluid[i]), d.rho[i], d.p[i]});
        s.ids.push_back(ids[i]);
        s.acceleration.insert(s.acceleration.end(), {d.a[i].x, d.a[i].y});
        ++s.count;
    }
    return s;
}

std::optional<ParticleStats> Simulation::particle_stats() const {
    if (!impl_->particles) return std::nullopt;
    const sph::ParticleFluid& p = *impl_->particles;
    return ParticleStats{p.alive(), p.refused(), p.last_substeps(), p.capped_steps()};
}

std::optional<FrameStats> Simulation::take_frame_stats() {
    if (!impl_->stats) return std::nullopt;
    std::optional<FrameStats> s = impl_->stats->take();
    if (s) s->gpu_ms = impl_->pipeline->frame_gpu_ms(s->frame);
    return s;
}

const DeviceInfo& Simulation::device() const { return impl_->ctx->info(); }
std::size_t Simulation::device_bytes() const {
    std::size_t total = 0;
    for (const auto& s : impl_->systems) total += s->device_bytes();
    return total;
}
std::size_t Simulation::validation_messages() const { return impl_->ctx->validation_message_count(); }
std::vector<std::string> Simulation::validation_message_texts() const { return impl_->ctx->validation_messages(); }
const SceneConfig& Simulation::scene() const { return impl_->scene; }

int Simulation::frames_in_flight() { return frame::kFramesInFlight; }
void Simulation::prepare() { impl_->pipeline->prepare(); }

void Simulation::set_particle_export(const ExportRequest& request) {
    if (impl_->particles) impl_->particles->set_export(request);
}
const ParticleExport* Simulation::particle_export() const {
    if (!impl_->particles || impl_->particles->latest_export().frame < 0) return nullptr;   // the game's (owner 0)
    return &impl_->particles->latest_export();
}
std::vector<ParticleId> Simulation::add_particles(std::span<const ParticleSpawn> particles) {
    if (!impl_->particles) return std::vector<ParticleId>(particles.size(), kNoParticle);
    // Slots freed in the frames the next advance() waits for are reused: harvest them first,
    // so the ids handed out do not depend on when the caller last waited.
    prepare();
    return impl_->particles->spawn(particles, impl_->pipeline->frames() - frame::kFramesInFlight);
}
void Simulation::edit_particles(std::span<const ParticleEdit> edits) {
    if (impl_->particles) impl_->particles->edit(edits);
}
void Simulation::remove_particles(std::span<const ParticleId> ids) {
    std::vector<ParticleEdit> edits;
    for (ParticleId id : ids) edits.push_back({id, kRemove});
    edit_particles(edits);
}
void Simulation::push_particles(glm::vec2 center, float radius, glm::vec2 dv) {
    if (impl_->particles) impl_->particles->push(center, radius, dv);
}
bool Simulation::move_obstacle(std::size_t index, const Obstacle& where, glm::vec2 velocity) {
    return impl_->particles && impl_->particles->move_obstacle(index, where, velocity);
}
std::vector<Rejection> Simulation::take_particle_rejections() {
    return impl_->particles ? impl_->particles->take_rejections() : std::vector<Rejection>{};
}
double Simulation::deposit_dye(int layer, const Box& region, double amount) {
    return impl_->grid ? impl_->grid->deposit_dye(layer, region, amount) : 0.0;
}
std::uint64_t Simulation::take_dye(int layer, const Box& region, double up_to) {
    return impl_->grid ? impl_->grid->take_dye(layer, region, up_to) : 0;
}
std::vector<DyeTake> Simulation::take_dye_reports() {
    return impl_->grid ? impl_->grid->take_reports() : std::vector<DyeTake>{};
}
void Simulation::splat(const Splat& s) {
    if (impl_->grid) impl_->grid->splat(s);
}
const Player* Simulation::player() const { return impl_->player ? &impl_->player->player() : nullptr; }
void Simulation::set_player_input(const PlayerInputs& inputs) {
    if (impl_->player) impl_->player->set_input(inputs);
}
std::vector<PlayerRecord> Simulation::take_player_records() {
    return impl_->player ? impl_->player->take_records() : std::vector<PlayerRecord>{};
}
std::string Simulation::player_csv_header() const {
    return impl_->player ? slosh::player_csv_header(impl_->player->particle_fluids(), impl_->player->dye_layers()) : "";
}

std::uint64_t Simulation::fence_waits() const { return impl_->pipeline->fence_waits(); }
std::uint64_t Simulation::blocking_submits() const { return impl_->ctx->blocking_submits(); }

}  // namespace slosh
