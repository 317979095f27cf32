#pragma once
// The solver contract: what the frame pipeline (engine/frame/pipeline.hpp) asks of every
// system it runs — the grid fluid, the particle fluid, and any system that joins them. A
// system records its work into the frame's command buffer, hears back when that frame has
// finished on the GPU, and draws itself. It never sees frame slots, fences or submissions.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "frame/frame.hpp"
#include "gpu/recorder.hpp"
#include "render/target.hpp"

namespace slosh::frame {

class System {
public:
    virtual ~System() = default;

    // "grid", "particles": the scene key the system comes from.
    virtual std::string_view name() const = 0;

    // Bytes of per-frame status words the system's kernels write (statistics, lists); the
    // pipeline lays them out after the frame's StatusHeader, clears them to zero at the
    // start of every frame, and hands them back in harvest(). 0 = none.
    virtual std::size_t status_bytes() const { return 0; }

    // Records one step [step.t, step.t + step.dt) of the frame.
    virtual void record_step(FrameContext& frame, const Step& step) = 0;

    // After the frame's last step, before rendering: copies of the frame's end state for the
    // host (exports), read back in harvest().
    virtual void record_frame_end(FrameContext& frame) { (void)frame; }

    // A frame this system recorded has finished on the GPU and reported no blow-up: its
    // status words (status_bytes() of them) and its readback spans can be read now.
    virtual void harvest(const Retired& retired) { (void)retired; }

    // Where the system draws in the compositing order, and the drawing. A system that draws
    // nothing (an observer, e.g. the frame statistics) says so and is never asked to draw.
    virtual bool draws() const { return true; }
    virtual render::Layer layer() const = 0;
    virtual void record_render(gpu::Recorder& rec, const render::Target& target) const = 0;

    // The passes one step records with every source active, in order, from a dry recording
    // of the code that really records them (so a list can never drift from the code).
    virtual std::vector<std::string_view> step_passes() = 0;

    // Device memory the system holds.
    virtual std::size_t device_bytes() const = 0;
};

// A system's memory rule, checked against the device before the system is created
// (Simulation::create refuses a scene that does not fit, naming the key).
struct MemoryNeed {
    std::string key;            // the scene key a refusal names, e.g. "grid.size"
    std::string value;          // its value as the refusal shows it, e.g. "8192x8192"
    std::size_t bytes = 0;      // device memory the system will allocate
    std::size_t largest = 0;    // of it, its largest single buffer (one allocation each)
    // of its buffers, the largest a kernel reads as a texel buffer (4-byte texels; 0: none)
    std::size_t largest_texel_bytes = 0;
    double budget = 1.0;        // the fraction of the device's memory it may take
    std::string budget_text;    // "at most 80%"
};

}  // namespace slosh::frame
