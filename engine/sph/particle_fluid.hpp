#pragma once
// Multi-fluid SPH on the GPU (Müller et al. 2003, 2005; docs/kernels.md "Particle fluid").
// Owns the particle buffers (structure of arrays) and the neighbour grid, records the
// passes of a substep, imports new particles written by the host, renders the liquid.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>

#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "gpu/recorder.hpp"
#include "slosh/scene.hpp"
#include "sph/emission.hpp"
#include "sph/push.hpp"

namespace slosh::gpu { class Context; }

namespace slosh::sph {

// Host copies of the particle buffers (tests, --dump).
struct ParticleData {
    std::vector<glm::vec2> x, v, a;
    std::vector<float> m, rho, p;
    std::vector<std::uint32_t> fluid;
};

// Frame statistics the integrate pass writes into the frame's status buffer.
struct FrameStats {
    float max_speed = 0, max_accel = 0;
    std::vector<std::uint32_t> killed;
};

class ParticleFluid {
public:
    static constexpr int kSlots = 2;   // import buffers, one per frame in flight

    ParticleFluid(gpu::Context& ctx, const ParticleConfig& cfg, glm::vec2 domain, const RenderConfig& render);
    ~ParticleFluid();

    // Bytes of the status buffer a frame needs: the header and the kill list.
    std::size_t status_bytes() const;

    // Host-side emission for the grid step [t, t + dt) of frame `frame` (import slot
    // frame % kSlots), then the substeps. Emission past capacity is refused and counted.
    void record_step(gpu::Recorder& rec, int frame, double t, double dt, int step);
    // What frame `frame` reported once it finished (kills, max speed and acceleration).
    void harvest(int frame, const void* status);
    void record_render(gpu::Recorder& rec, const gpu::Buffer& image, int out_w, int out_h, bool clear) const;

    // The passes (public for tests).
    void record_import(gpu::Recorder& rec, int frame, const std::vector<ParticleRecord>& records);
    void record_bin(gpu::Recorder& rec, int step = 0);   // bin, prefix_sum, scatter, sort_cells
    void record_density(gpu::Recorder& rec);
    void record_forces(gpu::Recorder& rec);
    void record_integrate(gpu::Recorder& rec, float dt);
    void record_substep(gpu::Recorder& rec, float dt, int step);

    // Places particles into free slots (lowest first) and returns their records; refused
    // ones are counted. Blocks are placed at construction.
    std::vector<ParticleRecord> allocate(const std::vector<NewParticle>& particles, int frame);
    // Blocking: writes records now (tests, the initial blocks).
    void import_now(const std::vector<ParticleRecord>& records);
    ParticleData download() const;
    std::vector<std::uint32_t> download_sorted() const;       // the neighbour grid's index list
    std::vector<std::uint32_t> download_cell_start() const;
    std::vector<std::uint32_t> download_cell_count() const;

    const ParticleConfig& config() const { return cfg_; }
    std::uint32_t count() const { return count_; }      // slots in use or used (high-water mark)
    std::uint32_t alive() const { return alive_; }
    std::uint64_t refused() const { return refused_; }
    int substeps_for(int frame, double dt) const;
    int last_substeps() const { return last_substeps_; }
    glm::ivec2 cells() const { return cells_; }
    std::size_t device_bytes() const;
    std::vector<std::string> step_pass_names() const;

private:
    SphPush push(const gpu::Recorder& rec, float dt = 0.0f, std::uint32_t extra = 0) const;
    std::uint32_t threads() const { return std::max<std::uint32_t>(count_, 1); }

    gpu::Context& ctx_;
    ParticleConfig cfg_;
    glm::vec2 domain_;
    glm::ivec2 cells_{1, 1};
    std::uint32_t n_cells_ = 1;
    std::uint32_t count_ = 0, alive_ = 0;
    std::uint64_t refused_ = 0;
    int last_substeps_ = 0;
    Emitters emitters_;
    std::vector<std::uint32_t> free_slots_;          // sorted descending: back() is the lowest
    std::map<int, FrameStats> stats_;                // by frame, until used
    float initial_speed_ = 0;

    gpu::Buffer pos_, vel_, acc_, mass_, fluid_, density_, pressure_;
    gpu::Buffer cell_, sorted_, cell_start_, cell_count_, block_sums_, cursor_;
    gpu::Buffer fluids_, solids_, kill_, system_, render_params_;
    // Per frame slot: the host-visible records of that frame's imports. A buffer outgrown
    // mid-frame is kept (commands already refer to it) until the slot's next frame.
    struct ImportSlot {
        gpu::Buffer buffer;
        std::size_t used = 0;   // records
        int frame = -1;
        std::vector<gpu::Buffer> retired;
    };
    std::array<ImportSlot, kSlots> imports_;
    std::unique_ptr<gpu::Kernel> import_, bin_, scan_blocks_, scan_sums_, scan_add_, scatter_, sort_cells_,
        density_k_, forces_, integrate_, render_;
};

}  // namespace slosh::sph
