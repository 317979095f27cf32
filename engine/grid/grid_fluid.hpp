#pragma once
// Stam's grid fluid on the GPU. Owns the fields the scene needs and records its passes;
// step() reads like Stam's vel_step / dens_step.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "gpu/recorder.hpp"
#include "grid/push.hpp"
#include "slosh/scene.hpp"

namespace slosh::gpu { class Context; }

namespace slosh::grid {

// One field (one or more planes of (W+2)*(H+2) floats) with the buffers its passes
// ping-pong between, and its pipeline variants (plane count and kinds specialised).
// `cur` holds the field; the others are scratch.
struct Field {
    int planes = 0;
    std::vector<gpu::Buffer> buffers;   // 2, or 3 for Jacobi diffusion
    int cur = 0;
    std::unique_ptr<gpu::Kernel> diffuse, advect;   // null when the field never does that
    const gpu::Buffer& current() const { return buffers[std::size_t(cur)]; }
    explicit operator bool() const { return planes > 0; }
};

enum class FieldId { Velocity, Dye, Pressure, Divergence };

class GridFluid {
public:
    GridFluid(gpu::Context& ctx, const GridConfig& cfg, float dt, const RenderConfig& render);
    ~GridFluid();

    // One time step starting at time t: sources, velocity step, density step.
    void record_step(gpu::Recorder& rec, double t, int step);
    // Composites the dye layers into `image` (out_w*out_h RGBA8, row 0 on top).
    void record_render(gpu::Recorder& rec, const gpu::Buffer& image, int out_w, int out_h) const;

    // The passes, public so tests can run them one at a time.
    void record_sources(gpu::Recorder& rec, double t, int step);
    void record_velocity_step(gpu::Recorder& rec, int step);
    void record_density_step(gpu::Recorder& rec, int step);
    void record_diffuse(gpu::Recorder& rec, Field& f, const std::array<float, 8>& c, int iterations);
    // Projection `which` (0: after diffusion, 1: after advection); with warm start each has
    // its own pressure, the initial guess of its next solve.
    void record_project(gpu::Recorder& rec, int step, int which = 0);
    void record_advect(gpu::Recorder& rec, Field& f, const Field& by);

    // Blocking host access (tests, --dump): every plane of a field, solid cells included.
    std::vector<float> download(FieldId id) const;
    void upload(FieldId id, const std::vector<float>& values);

    const GridConfig& config() const { return cfg_; }
    int cells() const { return (cfg_.width + 2) * (cfg_.height + 2); }
    bool has_velocity() const { return bool(velocity_); }
    int layers() const { return dye_.planes; }
    Field& velocity() { return velocity_; }
    Field& dye() { return dye_; }
    std::size_t device_bytes() const;

    // Passes one step records when every source is active.
    std::vector<std::string> step_pass_names() const;

private:
    GridHeader header(const gpu::Recorder& rec) const;
    std::array<float, 8> dye_coefficients() const;
    Field make_field(int planes, bool diffuses, bool advects, std::uint32_t kinds);
    const Field& field(FieldId id) const;

    gpu::Context& ctx_;
    GridConfig cfg_;
    float dt_;
    gpu::Buffer solid_;
    gpu::Buffer render_params_;
    Field velocity_, dye_, divergence_field_;
    std::array<Field, 2> pressure_fields_;   // [1] only with warm start
    std::vector<bool> splat_done_;
    std::unique_ptr<gpu::Kernel> add_source_, divergence_, pressure_, subtract_gradient_, render_;
};

}  // namespace slosh::grid
