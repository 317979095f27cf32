#include "stats/frame_stats.hpp"

#include <algorithm>
#include <cstring>

#include "gpu/context.hpp"
#include "grid/grid_fluid.hpp"
#include "grid/push.hpp"
#include "sph/particle_fluid.hpp"

namespace slosh::stats {

namespace {

constexpr std::uint32_t kLocal = 256;   // the reductions' workgroup (kernels/stats.glsl)

std::uint32_t rows_for(std::size_t items) { return std::uint32_t(std::max<std::size_t>(1, (items + kLocal - 1) / kLocal)); }

// kernels/stats_particles.comp
struct ParticlesPush {
    VkDeviceAddress status, mass, fluid, vel, partials;
    std::uint32_t count, tag;
};
static_assert(sizeof(ParticlesPush) == 48);

// kernels/stats_grid.comp
struct GridPush {
    grid::GridHeader g;
    VkDeviceAddress dye, velocity, partials;
    std::uint32_t has_velocity, pad;
};
static_assert(offsetof(GridPush, dye) == 32 && sizeof(GridPush) == 64);

// kernels/stats_sum.comp
struct SumPush {
    VkDeviceAddress status, partials, result;
    std::uint32_t rows, columns, sums, tag;
};
static_assert(sizeof(SumPush) == 40);

float word(const frame::Span& span, std::size_t k) {
    float v = 0;
    std::memcpy(&v, span.host + 4 * k, 4);
    return v;
}

}  // namespace

FrameStatsSystem::FrameStatsSystem(gpu::Context& ctx, const grid::GridFluid* grid, const sph::ParticleFluid* particles)
    : grid_(grid), particles_(particles) {
    sum_k_ = std::make_unique<gpu::Kernel>(ctx, "stats_sum", sizeof(SumPush), kLocal);
    if (grid_) {
        layers_ = grid_->layers();
        cell_area_ = double(grid_->config().h()) * double(grid_->config().h());
        const bool mac = grid_->config().layout == GridLayout::Mac;
        grid_k_ = std::make_unique<gpu::Kernel>(ctx, "stats_grid", sizeof(GridPush), kLocal, 1,
                                                std::vector<std::uint32_t>{std::uint32_t(layers_), mac ? 1u : 0u});
        grid_partials_ = gpu::Buffer(ctx, std::size_t(rows_for(std::size_t(grid_->cells()))) * std::size_t(layers_ + 1) * 4);
    }
    if (particles_) {
        fluids_ = int(particles_->config().fluids.size());
        particles_k_ = std::make_unique<gpu::Kernel>(ctx, "stats_particles", sizeof(ParticlesPush), kLocal, 1,
                                                     std::vector<std::uint32_t>{std::uint32_t(fluids_)});
        particle_partials_ = gpu::Buffer(
            ctx, std::size_t(rows_for(std::size_t(particles_->config().capacity))) * std::size_t(2 * fluids_ + 1) * 4);
    }
}

FrameStatsSystem::~FrameStatsSystem() = default;

std::size_t FrameStatsSystem::device_bytes() const { return grid_partials_.size() + particle_partials_.size(); }

void FrameStatsSystem::record_step(frame::FrameContext& frame, const frame::Step& step) {
    FrameStats& s = pending_[frame.frame].stats;
    s.frame = frame.frame;
    s.dt = step.dt;
    s.time = step.t + step.dt;
    ++s.steps;
    if (particles_) s.substeps += particles_->last_substeps();
    if (grid_ && grid_->has_velocity()) {
        s.pressure_solves += 2;
        if (const gpu::Buffer* control = grid_->pressure_control()) {
            // The stop's record of this step's two solves, copied before the next step resets it.
            Pending::Solves solves{frame.readback(8 * 4), {grid_->pressure_cap(0), grid_->pressure_cap(1)}};
            frame.rec.copy(*control, *solves.control.buffer, 8 * 4, 0, solves.control.offset);
            pending_[frame.frame].solves.push_back(solves);
        } else {
            // Every round of a projection by increments (grid.pressure_refinements) counts.
            s.pressure_iterations += 2 * grid_->config().pressure_iterations * grid_->config().pressure_refinements;
        }
    }
}

void FrameStatsSystem::record_frame_end(frame::FrameContext& frame) {
    Pending& p = pending_[frame.frame];
    gpu::Recorder& rec = frame.rec;
    rec.pass("stats", std::max(0, p.stats.steps - 1));
    if (grid_) {
        const std::uint32_t columns = std::uint32_t(layers_ + 1), rows = rows_for(std::size_t(grid_->cells()));
        const GridConfig& cfg = grid_->config();
        GridPush gp{{grid_->solid_address(), rec.status(), cfg.width, cfg.height, cfg.h(), rec.tag()},
                    grid_->current_address(grid::FieldId::Dye),
                    grid_->current_address(grid::FieldId::Velocity),
                    grid_partials_.address(),
                    grid_->has_velocity() ? 1u : 0u,
                    0};
        rec.dispatch(*grid_k_, std::uint32_t(grid_->cells()), 1, gp);
        p.grid = frame.readback(columns * 4);
        rec.dispatch(*sum_k_, kLocal, 1,
                     SumPush{rec.status(), grid_partials_.address(), p.grid.address, rows, columns, columns - 1, rec.tag()});
    }
    if (particles_) {
        const std::uint32_t columns = std::uint32_t(2 * fluids_ + 1), count = particles_->count();
        const sph::ParticleFluid::Columns c = particles_->columns();
        rec.dispatch(*particles_k_, std::max<std::uint32_t>(count, 1), 1,
                     ParticlesPush{rec.status(), c.mass, c.fluid, c.vel, particle_partials_.address(), count, rec.tag()});
        p.particles = frame.readback(columns * 4);
        rec.dispatch(*sum_k_, kLocal, 1,
                     SumPush{rec.status(), particle_partials_.address(), p.particles.address, rows_for(count), columns,
                             columns - 1, rec.tag()});
    }
}

void FrameStatsSystem::harvest(const frame::Retired& retired) {
    auto it = pending_.find(retired.frame);
    if (it == pending_.end()) return;
    Pending& p = it->second;
    FrameStats& s = p.stats;
    if (p.grid) {
        for (int k = 0; k < layers_; ++k) s.dye_total.push_back(double(word(p.grid, std::size_t(k))) * cell_area_);
        s.grid_max_speed = word(p.grid, std::size_t(layers_));
    }
    for (const Pending::Solves& solves : p.solves)
        for (int k = 0; k < 2; ++k) {
            std::uint32_t w[2];   // converged, used (pressure_residual.comp)
            std::memcpy(w, solves.control.host + 16 * k, sizeof(w));
            s.pressure_converged += w[0] != 0 ? 1 : 0;
            s.pressure_iterations += w[0] != 0 ? int(w[1]) : solves.cap[k];
        }
    if (p.particles) {
        for (int k = 0; k < fluids_; ++k) {
            s.fluid_mass.push_back(double(word(p.particles, std::size_t(k))));
            const auto n = std::uint32_t(word(p.particles, std::size_t(fluids_ + k)));   // exact below 2^24
            s.fluid_particles.push_back(n);
            s.particles_alive += n;
        }
        s.particle_max_speed = word(p.particles, std::size_t(2 * fluids_));
    }
    ready_.push_back(std::move(s));
    pending_.erase(it);
}

std::optional<FrameStats> FrameStatsSystem::take() {
    if (ready_.empty()) return std::nullopt;
    FrameStats s = std::move(ready_.front());
    ready_.pop_front();
    return s;
}

}  // namespace slosh::stats
