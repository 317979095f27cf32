#pragma once
// Multi-fluid SPH on the GPU (Müller et al. 2003, 2005; docs/kernels.md "Particle fluid").
// Owns the particle buffers (structure of arrays) and the neighbour grid, records the
// passes of a substep, imports new particles written by the host, renders the liquid.
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <memory>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "gpu/recorder.hpp"
#include "slosh/exchange.hpp"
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

// The neighbour grid's prefix sum runs in two levels of 1024-value blocks (scan_blocks, then
// scan_sums over the block totals in one workgroup): at most 1024 × 4096 cells, the scene's
// kMaxNeighbourCells (checked in particle_fluid.cpp).

class ParticleFluid final : public frame::System {
public:
    // The neighbour-grid cells a configuration needs (ceil(w/h) × ceil(h_domain/h)), in 64 bits.
    static std::uint64_t neighbour_cells_needed(const ParticleConfig& cfg, glm::vec2 domain);
    // Device memory a particle system of this configuration allocates, and the share of the
    // device it may take (checked before anything is allocated).
    static frame::MemoryNeed memory_need(const ParticleConfig& cfg, glm::vec2 domain);

    ParticleFluid(gpu::Context& ctx, const ParticleConfig& cfg, glm::vec2 domain, const RenderConfig& render);
    ~ParticleFluid() override;

    // --- the solver contract -------------------------------------------------------------
    std::string_view name() const override { return "particles"; }
    // The frame's statistics (SphStats, kernels/sph_types.glsl): max |v|, |a|, the kill list.
    std::size_t status_bytes() const override;
    // Host-side emission for the step, imported by a pass, then the substeps. Emission past
    // capacity is refused and counted.
    void record_step(frame::FrameContext& frame, const frame::Step& step) override;
    // What a finished frame reported (kills, max speed and acceleration).
    void harvest(const frame::Retired& retired) override;
    // The frame's export (export_request()), when one is asked for.
    void record_frame_end(frame::FrameContext& frame) override;
    render::Layer layer() const override { return render::Layer::Liquid; }
    void record_render(gpu::Recorder& rec, const render::Target& target) const override;
    std::vector<std::string_view> step_passes() override;
    std::size_t device_bytes() const override;

    // --- live exchange (slosh/exchange.hpp): host writes are applied at the start of the next
    // frame recorded, in the "edit" pass (moved obstacles, edits, impulses) and the "import"
    // pass (new particles), before its first substep.
    // Each owner (slosh/exchange.hpp ParticleEdit::owner) has its own export request and
    // rejections: the game (0) and the engine's own clients do not see each other's.
    void set_export(const ExportRequest& request, std::uint32_t owner = 0);   // from the next frame; no attributes = off
    const ParticleExport& latest_export(std::uint32_t owner = 0) const;
    // The owner's export of exactly frame `frame`, while it is among the last few harvested
    // (clients that must not depend on when the caller waited read the retired frame's).
    const ParticleExport* export_of(std::uint32_t owner, int frame) const;
    // New particles for the next frame; their ids (kNoParticle for one refused: capacity full).
    // Slots freed in frames up to `retired` are reused.
    std::vector<ParticleId> spawn(std::span<const ParticleSpawn> particles, int retired);
    void edit(std::span<const ParticleEdit> edits);
    void push(glm::vec2 center, float radius, glm::vec2 dv);
    // Moves obstacle `index` of the particle system (a kinematic solid: particles it meets take
    // its velocity into account); false when there is no such obstacle or the shape differs.
    bool move_obstacle(std::size_t index, const Obstacle& where, glm::vec2 velocity);
    std::size_t obstacle_count() const { return solids_host_.size(); }
    // Only the first `n` obstacles are drawn (all by default): the ones after them collide
    // but draw themselves (the player's sponge).
    void set_drawn_obstacles(std::size_t n) { drawn_obstacles_ = n; }
    // The owner's edits the GPU rejected, from harvested frames, oldest first; taken once.
    std::vector<Rejection> take_rejections(std::uint32_t owner = 0);

    // --- the passes: a substep is written in these; tests run them one by one ------------
    void record_bin(gpu::Recorder& rec, int step = 0);   // bin, prefix_sum, scatter, sort_cells
    void record_density(gpu::Recorder& rec);
    void record_forces(gpu::Recorder& rec);
    void record_integrate(gpu::Recorder& rec, float dt);
    void record_substep(gpu::Recorder& rec, float dt, int step);

    // Places particles into free slots (lowest first) and returns their records; refused
    // ones are counted. Slots freed by kill zones in frames up to `retired` are reused.
    std::vector<ParticleRecord> allocate(const std::vector<NewParticle>& particles, int retired);
    // Blocking: writes records now (tests, the initial blocks).
    void import_now(const std::vector<ParticleRecord>& records);
    ParticleData download() const;
    std::vector<std::uint32_t> download_ids() const;          // per slot: the stable id (kNoParticle: free)
    std::vector<std::uint32_t> download_sorted() const;       // the neighbour grid's index list
    std::vector<std::uint32_t> download_cell_start() const;
    std::vector<std::uint32_t> download_cell_count() const;

    // The particle buffers, for observers that read them at a frame's end (frame statistics).
    struct Columns {
        VkDeviceAddress pos, vel, mass, fluid;
    };
    Columns columns() const { return {pos_.address(), vel_.address(), mass_.address(), fluid_.address()}; }

    const ParticleConfig& config() const { return cfg_; }
    std::uint32_t count() const { return count_; }      // slots in use or used (high-water mark)
    std::uint32_t alive() const { return alive_; }
    std::uint64_t refused() const { return refused_; }
    // Substeps for a step of `dt` from the statistics of frame `retired`; kMaxSubsteps + 1
    // when the rule asks for more than kMaxSubsteps (sph/time_step.hpp).
    int substeps_for(int retired, double dt) const;
    // Steps that asked for more than kMaxSubsteps and ran at the cap.
    std::uint64_t capped_steps() const { return capped_steps_; }
    int last_substeps() const { return last_substeps_; }
    glm::ivec2 cells() const { return cells_; }

private:
    // Frame statistics the integrate pass writes into the frame's SphStats.
    struct FrameStats {
        float max_speed = 0, max_accel = 0;
        std::vector<std::uint32_t> killed;
    };
    // The host's writes queued for the next frame: the "edit" pass.
    void record_host_writes(frame::FrameContext& frame, int step);
    void harvest_edits(int frame);
    void harvest_export(int frame);
    // Records the step's passes: the import (when `import_count` > 0) and the substeps.
    void record(gpu::Recorder& rec, VkDeviceAddress records, std::uint32_t import_count, int substeps, double dt,
                int step);
    void record_import(gpu::Recorder& rec, VkDeviceAddress records, std::uint32_t count);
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
    std::uint64_t capped_steps_ = 0;
    Emitters emitters_;
    std::vector<std::uint32_t> free_slots_;          // sorted descending: back() is the lowest
    // A particle's id is (generation << 24) | index; a freed index comes back with the next
    // generation, so an old id never names a new particle (for 256 reuses of one index).
    std::vector<std::uint8_t> generation_;
    std::vector<ParticleRecord> queued_spawns_;
    std::vector<ParticleEdit> queued_edits_;
    struct Impulse {
        glm::vec2 center;
        float radius;
        glm::vec2 dv;
    };
    std::vector<Impulse> queued_impulses_;
    std::vector<SolidBlock> solids_host_;
    std::size_t drawn_obstacles_ = std::numeric_limits<std::size_t>::max();
    bool solids_moved_ = false;
    std::map<std::uint32_t, ExportRequest> export_requests_;
    // What a recorded frame will hand back when it retires.
    struct PendingExport {
        bool region = false;
        std::uint32_t slots = 0, max_rows = 0;
        std::uint32_t mask = 0;
        std::array<frame::Span, kAttributeCount> columns{};   // without a region: per attribute
        std::array<std::uint32_t, kAttributeCount> column_word{};   // with a region: offsets in `words`
        frame::Span words;
    };
    std::map<int, std::map<std::uint32_t, PendingExport>> pending_exports_;   // by frame, then owner
    void record_export(frame::FrameContext& frame, const ExportRequest& request, PendingExport& pending);
    struct PendingEdits {
        std::vector<ParticleEdit> edits;
        frame::Span rejected;
    };
    std::map<int, PendingEdits> pending_edits_;
    std::map<std::uint32_t, ParticleExport> latest_exports_;
    std::map<std::uint32_t, std::map<int, ParticleExport>> recent_exports_;   // per owner, the last few frames
    std::vector<Rejection> rejections_;
    static const ParticleExport kNoExport;
    std::map<int, FrameStats> stats_;                // by frame, until used
    float initial_speed_ = 0;

    gpu::Buffer pos_, vel_, acc_, mass_, fluid_, density_, pressure_;
    gpu::Buffer cell_, sorted_, cell_start_, cell_count_, block_sums_, cursor_, id_, slot_of_;
    gpu::Buffer fluids_, solids_, kill_, system_, render_params_;
    // Where the integrate pass writes its statistics: the frame's region while a frame is
    // recorded, else this scratch buffer (passes run one by one, blocking imports).
    gpu::Buffer scratch_stats_;
    VkDeviceAddress stats_target_ = 0;
    std::unique_ptr<gpu::Kernel> import_, bin_, scan_blocks_, scan_sums_, scan_add_, scatter_, sort_cells_,
        density_k_, forces_, integrate_, render_, edit_, impulse_, export_;
};

}  // namespace slosh::sph
