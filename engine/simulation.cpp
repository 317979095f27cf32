#include "slosh/simulation.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <deque>
#include <map>

#include "gpu/context.hpp"
#include "gpu/recorder.hpp"
#include "grid/grid_fluid.hpp"
#include "sph/particle_fluid.hpp"

namespace slosh {

namespace {

constexpr int kSlots = 2;                   // frames in flight
constexpr std::uint32_t kNoTag = 0xffffffffu;
constexpr std::uint32_t kMaxTimestamps = 4096;

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string gib(double bytes) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
    return text;
}

constexpr std::size_t kStatusHeader = 32;      // kernels/common.glsl Status, before killed_index[]
constexpr std::size_t kBytesPerParticle = 48;  // the SoA buffers of engine/sph

// Device memory the grid will allocate, before allocating it.
std::size_t grid_bytes_estimate(const GridConfig& g) {
    const std::size_t cells = std::size_t(g.width + 2) * std::size_t(g.height + 2);
    std::size_t planes = 1;   // solid mask
    if (g.has_velocity()) planes += 2 * 3 + 2 + 1 + (g.pressure_warm_start ? 2 : 0);
    planes += g.layers.size() * 3;
    return planes * cells * sizeof(float);
}

}  // namespace

std::string Blowup::message() const {
    const std::string where = " at step " + std::to_string(step) + " (frame " + std::to_string(frame) + ")";
    if (kind == Kind::Cfl)
        return "numerical blow-up: pass '" + pass + "' moved " + std::to_string(values) +
               " particle(s) more than the kernel radius h in one substep" + where +
               ": the time step is unstable for these speeds; lower particles.cfl or raise particles.substeps";
    return "numerical blow-up: pass '" + pass + "' wrote " + std::to_string(values) + " non-finite value(s)" + where +
           "; reduce time.dt or the forces, or raise the solver iterations";
}

struct Simulation::Impl {
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        bool in_flight = false;
        gpu::Buffer status;
        gpu::Buffer image, image_readback;
        std::unique_ptr<gpu::TimestampPool> timestamps;
        std::vector<gpu::PassMark> passes;
        std::uint32_t stamps = 0, dispatches = 0;
        int frame = 0, first_step = 0;
        bool rendered = false;
    };

    SceneConfig scene;
    SimulationOptions options;
    std::unique_ptr<gpu::Context> ctx;
    std::unique_ptr<grid::GridFluid> grid;
    std::unique_ptr<sph::ParticleFluid> particles;
    std::array<Slot, kSlots> slots;
    std::deque<int> order;                   // slots in flight, oldest first
    std::deque<Image> ready;
    std::optional<Blowup> blowup;
    int out_w = 0, out_h = 0;
    int frames = 0, steps = 0;
    std::uint32_t last_dispatches = 0;
    // Profiling: per pass name, per-frame totals.
    std::vector<std::string> pass_order;
    std::map<std::string, std::vector<double>> pass_ms, pass_dispatches;
    std::vector<double> frame_gpu_ms, frame_dispatches;

    ~Impl() {
        if (!ctx) return;
        vkDeviceWaitIdle(ctx->device());
        for (Slot& s : slots) {
            if (s.fence) vkDestroyFence(ctx->device(), s.fence, nullptr);
            if (s.cmd) vkFreeCommandBuffers(ctx->device(), ctx->pool(), 1, &s.cmd);
        }
        grid.reset();
        particles.reset();
        for (Slot& s : slots) s = Slot{};
    }

    void harvest(Slot& s) {
        SLOSH_VK(vkWaitForFences(ctx->device(), 1, &s.fence, VK_TRUE, UINT64_MAX));
        s.in_flight = false;
        s.status.invalidate();
        std::uint32_t status[8];
        std::memcpy(status, s.status.mapped(), sizeof(status));
        // A non-finite value outranks an unstable step: it is the harder failure.
        if (!blowup && (status[0] != kNoTag || status[5] != kNoTag)) {
            const bool finite = status[0] == kNoTag;
            const gpu::PassMark& p = s.passes.at(finite ? status[5] : status[0]);
            blowup = Blowup{finite ? Blowup::Kind::Cfl : Blowup::Kind::NonFinite, s.frame, s.first_step + p.step,
                            std::string(p.name), finite ? status[6] : status[1]};
        }
        if (blowup) return;   // no frame after a blow-up is delivered
        if (particles) particles->harvest(s.frame, s.status.mapped());
        if (s.timestamps) collect_profile(s);
        if (s.rendered) {
            s.image_readback.invalidate();
            Image img{s.frame, out_w, out_h, std::vector<std::uint8_t>(std::size_t(out_w) * out_h * 4)};
            std::memcpy(img.rgba.data(), s.image_readback.mapped(), img.rgba.size());
            ready.push_back(std::move(img));
        }
    }

    void collect_profile(const Slot& s) {
        const std::vector<double> ns = s.timestamps->read(s.stamps);
        std::map<std::string, double> ms, dispatches;
        for (std::size_t k = 0; k < s.passes.size() && k + 1 < ns.size(); ++k) {
            const gpu::PassMark& p = s.passes[k];
            const std::string name(p.name);
            if (!pass_ms.count(name)) pass_order.push_back(name);
            ms[name] += (ns[k + 1] - ns[k]) * 1e-6;
            dispatches[name] += p.dispatches;
            pass_ms[name];
        }
        for (auto& [name, value] : ms) {
            pass_ms[name].push_back(value);
            pass_dispatches[name].push_back(dispatches[name]);
        }
        frame_gpu_ms.push_back(ns.empty() ? 0 : ns.back() * 1e-6);
        frame_dispatches.push_back(s.dispatches);
    }

    void retire_oldest() {
        const int k = order.front();
        order.pop_front();
        harvest(slots[std::size_t(k)]);
    }

    bool advance(bool render) {
        if (blowup) return false;
        const int k = frames % kSlots;
        Slot& s = slots[std::size_t(k)];
        while (s.in_flight) retire_oldest();
        if (blowup) return false;

        SLOSH_VK(vkResetFences(ctx->device(), 1, &s.fence));
        SLOSH_VK(vkResetCommandBuffer(s.cmd, 0));
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        SLOSH_VK(vkBeginCommandBuffer(s.cmd, &bi));
        gpu::Recorder rec(s.cmd, s.timestamps.get());
        rec.status = s.status.address();
        const std::uint32_t clear[8] = {kNoTag, 0, 0, 0, 0, kNoTag, 0, 0};
        rec.update(s.status, clear, sizeof(clear));

        s.frame = frames;
        s.first_step = steps;
        for (int k2 = 0; k2 < scene.time.steps_per_frame; ++k2) {
            const double t = double(steps) * double(scene.time.dt);
            if (grid) grid->record_step(rec, t, k2);
            if (particles) particles->record_step(rec, frames, t, double(scene.time.dt), k2);
            ++steps;
        }
        s.rendered = render;
        if (render) {
            rec.pass("render", scene.time.steps_per_frame - 1);
            if (!s.image) {
                const std::size_t bytes = std::size_t(out_w) * out_h * 4;
                s.image = gpu::Buffer(*ctx, bytes);
                s.image_readback = gpu::Buffer(*ctx, bytes, gpu::Memory::Readback);
            }
            if (grid) grid->record_render(rec, s.image, out_w, out_h);
            if (particles) particles->record_render(rec, s.image, out_w, out_h, /*clear=*/!grid);
            if (!grid && !particles) rec.fill(s.image, 0xff000000u);
            rec.copy(s.image, s.image_readback, s.image.size());
        }
        rec.to_host();
        rec.finish();
        SLOSH_VK(vkEndCommandBuffer(s.cmd));
        s.passes = rec.passes();
        s.stamps = rec.timestamps_written();
        s.dispatches = last_dispatches = rec.dispatch_count();

        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &s.cmd;
        SLOSH_VK(vkQueueSubmit(ctx->queue(), 1, &si, s.fence));
        s.in_flight = true;
        order.push_back(k);
        ++frames;
        return true;
    }
};

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;

Result<std::unique_ptr<Simulation>> Simulation::create(const SceneConfig& scene, const SimulationOptions& options) {
    using R = Result<std::unique_ptr<Simulation>>;
    auto ctx = gpu::Context::create({options.device, options.validation});
    if (!ctx) return R(ctx.failure_info());
    auto impl = std::make_unique<Impl>();
    impl->scene = scene;
    impl->options = options;
    impl->ctx = std::move(ctx.value());
    gpu::Context& c = *impl->ctx;
    impl->out_w = options.render_width > 0 ? options.render_width : scene.render.width;
    impl->out_h = options.render_height > 0 ? options.render_height : scene.render.height;

    if (scene.grid) {
        const std::size_t need = grid_bytes_estimate(*scene.grid);
        const std::size_t have = c.info().device_local_bytes;
        if (have && double(need) > 0.8 * double(have))
            return R::failure(ErrorKind::OutOfMemory, scene.name + ": grid.size: " + std::to_string(scene.grid->width) + "x" +
                              std::to_string(scene.grid->height) + " needs " + gib(double(need)) +
                              " of device memory; allowed: at most 80% of " + c.info().name + "'s " +
                              gib(double(have)));
        impl->grid = std::make_unique<grid::GridFluid>(c, *scene.grid, scene.time.dt, scene.render);
    }
    if (scene.particles) {
        const ParticleConfig& pc = *scene.particles;
        glm::vec2 domain = pc.domain;
        if ((domain.x <= 0 || domain.y <= 0) && scene.grid)
            domain = glm::vec2(float(scene.grid->width), float(scene.grid->height)) * scene.grid->h();
        if (domain.x <= 0 || domain.y <= 0)
            return R::failure(ErrorKind::BadScene, scene.name + ": particles.domain: not set and there is no grid to take it from; "
                                           "allowed: [width, height] in metres, both > 0");
        const std::size_t need = std::size_t(pc.capacity) * kBytesPerParticle;
        const std::size_t have = c.info().device_local_bytes;
        if (have && double(need) > 0.5 * double(have))
            return R::failure(ErrorKind::OutOfMemory, scene.name + ": particles.capacity: " + std::to_string(pc.capacity) + " needs " +
                              gib(double(need)) + " of device memory; allowed: at most half of " + c.info().name +
                              "'s " + gib(double(have)));
        impl->particles = std::make_unique<sph::ParticleFluid>(c, pc, domain, scene.render);
    }

    for (Impl::Slot& s : impl->slots) {
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = c.pool();
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        SLOSH_VK(vkAllocateCommandBuffers(c.device(), &ai, &s.cmd));
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        SLOSH_VK(vkCreateFence(c.device(), &fi, nullptr, &s.fence));
        s.status = gpu::Buffer(c, impl->particles ? impl->particles->status_bytes() : kStatusHeader,
                               gpu::Memory::Readback);
        if (options.profile) s.timestamps = std::make_unique<gpu::TimestampPool>(c, kMaxTimestamps);
    }
    return R(std::unique_ptr<Simulation>(new Simulation(std::move(impl))));
}

bool Simulation::advance(bool render) { return impl_->advance(render); }

std::optional<Image> Simulation::take_image(bool wait) {
    while (impl_->ready.empty() && wait && !impl_->order.empty()) impl_->retire_oldest();
    if (impl_->ready.empty()) return std::nullopt;
    Image img = std::move(impl_->ready.front());
    impl_->ready.pop_front();
    return img;
}

void Simulation::finish() {
    while (!impl_->order.empty()) impl_->retire_oldest();
}

const std::optional<Blowup>& Simulation::blowup() const { return impl_->blowup; }
int Simulation::frames_submitted() const { return impl_->frames; }
double Simulation::time() const { return double(impl_->steps) * double(impl_->scene.time.dt); }
std::uint32_t Simulation::dispatches_per_step() const {
    return impl_->last_dispatches / std::uint32_t(std::max(1, impl_->scene.time.steps_per_frame));
}

std::vector<std::string> Simulation::step_passes() const {
    std::vector<std::string> names;
    if (impl_->grid) names = impl_->grid->step_pass_names();
    if (impl_->particles)
        for (const std::string& n : impl_->particles->step_pass_names()) names.push_back(n);
    return names;
}

Profile Simulation::profile() const {
    Profile p;
    p.frames = int(impl_->frame_gpu_ms.size());
    p.median_gpu_ms = median(impl_->frame_gpu_ms);
    p.median_dispatches = median(impl_->frame_dispatches);
    for (const std::string& name : impl_->pass_order)
        p.passes.push_back({name, median(impl_->pass_ms.at(name)), median(impl_->pass_dispatches.at(name))});
    return p;
}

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

ParticleSnapshot Simulation::particle_snapshot() {
    finish();
    ParticleSnapshot s;
    if (!impl_->particles) return s;
    const sph::ParticleData d = impl_->particles->download();
    for (std::size_t i = 0; i < d.m.size(); ++i) {
        if (d.m[i] <= 0) continue;
        s.rows.insert(s.rows.end(), {d.x[i].x, d.x[i].y, d.v[i].x, d.v[i].y, d.m[i], float(d.fluid[i]), d.rho[i], d.p[i]});
        ++s.count;
    }
    return s;
}

std::optional<ParticleStats> Simulation::particle_stats() const {
    if (!impl_->particles) return std::nullopt;
    const sph::ParticleFluid& p = *impl_->particles;
    return ParticleStats{p.alive(), p.refused(), p.last_substeps()};
}

const DeviceInfo& Simulation::device() const { return impl_->ctx->info(); }
std::size_t Simulation::device_bytes() const {
    return (impl_->grid ? impl_->grid->device_bytes() : 0) + (impl_->particles ? impl_->particles->device_bytes() : 0);
}
std::size_t Simulation::validation_messages() const { return impl_->ctx->validation_message_count(); }
std::vector<std::string> Simulation::validation_message_texts() const { return impl_->ctx->validation_messages(); }
const SceneConfig& Simulation::scene() const { return impl_->scene; }

}  // namespace slosh
