#pragma once
// Frame statistics (slosh/frame_stats.hpp) as an observer in the frame pipeline: a
// frame::System that simulates and draws nothing. It runs after every solver, so at the frame's
// end (record_frame_end) it reduces their end state on the GPU — the particle masses, counts and
// speeds per fluid, the dye per layer, the grid's speed — in two passes per system (a row of
// partial results per workgroup, then one workgroup joining the rows in a fixed order) into
// the frame's readback arena, and reads the result when the frame retires (harvest).
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "slosh/frame_stats.hpp"

namespace slosh::gpu { class Context; }
namespace slosh::grid { class GridFluid; }
namespace slosh::sph { class ParticleFluid; }

namespace slosh::stats {

class FrameStatsSystem final : public frame::System {
public:
    // Either system may be null (the scene does not have it).
    FrameStatsSystem(gpu::Context& ctx, const grid::GridFluid* grid, const sph::ParticleFluid* particles);
    ~FrameStatsSystem() override;

    std::string_view name() const override { return "stats"; }
    // Counts the particle substeps of each step (it runs after the solvers in every step).
    void record_step(frame::FrameContext& frame, const frame::Step& step) override;
    // The reduction passes ("stats").
    void record_frame_end(frame::FrameContext& frame) override;
    void harvest(const frame::Retired& retired) override;
    bool draws() const override { return false; }
    render::Layer layer() const override { return render::Layer::Hud; }
    void record_render(gpu::Recorder&, const render::Target&) const override {}
    std::vector<std::string_view> step_passes() override { return {}; }
    std::size_t device_bytes() const override;

    // The statistics of retired frames, oldest first; each handed out once.
    std::optional<FrameStats> take();

private:
    struct Pending {
        FrameStats stats;
        frame::Span grid, particles;   // the reductions' results, one float per column
        // Per step with grid.pressure_tolerance: a copy of the stop's control words and the caps.
        struct Solves {
            frame::Span control;
            int cap[2];
        };
        std::vector<Solves> solves;
    };
    const grid::GridFluid* grid_;
    const sph::ParticleFluid* particles_;
    int fluids_ = 0, layers_ = 0;
    double cell_area_ = 0;   // h^2 of the grid: dye sums to integrals
    gpu::Buffer grid_partials_, particle_partials_;
    std::unique_ptr<gpu::Kernel> grid_k_, particles_k_, sum_k_;
    std::map<int, Pending> pending_;
    std::deque<FrameStats> ready_;
};

}  // namespace slosh::stats
