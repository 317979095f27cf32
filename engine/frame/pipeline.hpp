#pragma once
// The frame pipeline: one command buffer per frame, kFramesInFlight frames on the GPU at
// once, no stall on the hot path. It owns everything per frame slot (command buffer, fence,
// status words, timestamps, upload and readback arenas, the rendered image) and runs the
// systems through the solver contract (frame/system.hpp):
//
//   advance(): wait for the slot's previous frame (n − kFramesInFlight) → harvest it (status:
//   blow-up?; each system's words; timestamps; the image) → record every step of every
//   system → [render: compositor] → submit with the slot's fence.
#include <vulkan/vulkan.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <cmath>

#include "frame/frame.hpp"
#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/recorder.hpp"
#include "slosh/image.hpp"
#include "slosh/simulation.hpp"

namespace slosh::frame {

struct PipelineOptions {
    int steps_per_frame = 1;
    double dt = 1.0 / 60.0;
    int width = 0, height = 0;        // rendered image
    std::uint32_t background = 0xff000000u;   // packed RGBA8, when no system draws
    bool profile = false;             // GPU timestamps per pass
    std::uint32_t style = 0;          // render::Style of the frames
    bool obstacle_layer = false;      // also the obstacles alone into Image::obstacles
};

class Pipeline {
public:
    Pipeline(gpu::Context& ctx, std::vector<System*> systems, const PipelineOptions& options);
    ~Pipeline();   // waits for the frames in flight
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    // Records and submits one frame; renders it when `render`. False once a blow-up has
    // been seen (no frame is recorded or delivered after it).
    bool advance(bool render);
    // The next rendered frame that has finished, in order; waits for it when `wait`.
    std::optional<Image> take_image(bool wait);
    // Waits for every frame in flight and harvests it.
    void finish();
    // Harvests the frames the next advance() would wait for (its slot's previous frame).
    void prepare();

    const std::optional<Blowup>& blowup() const { return blowup_; }
    int frames() const { return frames_; }
    long steps() const { return steps_; }
    // From the next frame on, each step of options.dt runs as 2^halvings steps of
    // dt / 2^halvings (0 to kMaxTimeRefinement); frames keep their length.
    void set_refinement(int halvings);
    int refinement() const { return refinement_; }
    int steps_per_frame() const { return options_.steps_per_frame << refinement_; }
    double step_dt() const { return std::ldexp(options_.dt, -refinement_); }
    // The simulated time: steps x dt, kept exact across a change of refinement.
    double time() const { return base_time_ + double(steps_ - base_steps_) * step_dt(); }
    std::uint32_t last_dispatches() const { return last_dispatches_; }
    Profile profile(int since = 0) const;   // over the harvested frames from `since` on
    // The GPU time of a harvested frame from its timestamps (options.profile); < 0 without.
    double frame_gpu_ms(int frame) const;
    std::vector<std::string> step_passes() const;
    // Fence waits so far: one per retired frame (the only wait on the hot path).
    std::uint64_t fence_waits() const { return fence_waits_; }

private:
    struct Slot;
    void retire_oldest();
    void harvest(Slot& s);
    void collect_profile(const Slot& s);

    gpu::Context& ctx_;
    std::vector<System*> systems_;
    PipelineOptions options_;
    std::vector<std::size_t> region_offset_;   // per system, in the status buffer
    std::size_t status_bytes_ = 0;
    std::vector<std::unique_ptr<Slot>> slots_;
    std::deque<int> order_;                    // slots in flight, oldest first
    std::deque<Image> ready_;
    std::optional<Blowup> blowup_;
    int frames_ = 0;
    long steps_ = 0;
    int refinement_ = 0;
    long base_steps_ = 0;                      // steps_ and the time when refinement_ was set
    double base_time_ = 0;
    std::uint32_t last_dispatches_ = 0;
    std::uint64_t fence_waits_ = 0;
    // Profiling: per pass name, per-frame totals, in first-recorded order.
    std::vector<std::string> pass_order_;
    std::vector<std::vector<double>> pass_ms_, pass_dispatches_;
    std::vector<std::vector<int>> pass_frames_;   // the frame of each pass_ms_ entry
    std::vector<double> frame_gpu_ms_, frame_dispatches_;   // per harvested frame, from frame 0
};

}  // namespace slosh::frame
