#pragma once
// The engine's public face: build a simulation from a scene, advance it frame by frame,
// collect rendered frames. One command buffer per frame; frames are pipelined (the CPU
// records frame n+1 while the GPU runs frame n) and read back only when rendered.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slosh/device.hpp"
#include "slosh/exchange.hpp"
#include "slosh/frame_stats.hpp"
#include "slosh/image.hpp"
#include "slosh/player.hpp"
#include "slosh/result.hpp"
#include "slosh/scene.hpp"
#include "slosh/snapshot.hpp"

namespace slosh {

// How obstacles appear in rendered frames.
enum class ObstacleDrawing {
    Draw,    // drawn into the frame (the default)
    Omit,    // left out
    Layer,   // left out of the frame and drawn alone, transparent, into Image::obstacles
};

struct SimulationOptions {
    std::string device;          // "" = best device; index or part of a name
    bool validation = false;     // Vulkan validation layers with a message counter
    bool profile = false;        // GPU timestamps per pass
    int render_width = 0;        // 0 = the scene's render size
    int render_height = 0;
    // Frames for compositing: the background has alpha 0 and what is drawn gives the alpha
    // (the dye's opacity, the liquid's coverage, the obstacles' edges), straight alpha.
    bool transparent = false;
    ObstacleDrawing obstacles = ObstacleDrawing::Draw;
    // Per-frame statistics (slosh/frame_stats.hpp), reduced on the GPU at each frame's end:
    // a few dispatches per frame, no wait. Take them with take_frame_stats().
    bool frame_stats = false;
};

struct PassProfile {
    std::string name;
    double median_ms = 0;        // per frame, median over profiled frames
    double median_dispatches = 0;
};

struct Profile {
    int frames = 0;
    std::vector<PassProfile> passes;   // in first-recorded order
    double median_gpu_ms = 0;          // whole frame, from timestamps
    double median_dispatches = 0;
};

// Particle bookkeeping for the run summary.
struct ParticleStats {
    std::uint32_t alive = 0;
    std::uint64_t refused = 0;     // emissions refused because the scene's capacity was full
    int substeps = 0;              // per grid step, last frame
    std::uint64_t capped_steps = 0;   // steps whose adaptive rule asked for more substeps than the cap (1000)
};

// A numerical blow-up: the first pass that wrote a non-finite value, or (particles) the
// first pass that moved a particle more than h in one substep — an unstable time step
// whose values are still finite —, that found more neighbours than a list holds, or whose
// energy and speed monitor fired: the mechanical energy above what the scene started with
// and its sources added (the "spray" blow-up), or the peak speed above its bound
// (docs/stability.md).
struct Blowup {
    enum class Kind { NonFinite, Cfl, Neighbours, Energy, Speed };
    Kind kind = Kind::NonFinite;
    int frame = 0;
    int step = 0;                // global step index
    std::string pass;
    std::uint32_t values = 0;    // how many values (or particles) that frame flagged
    double value = 0, bound = 0; // Energy (J per m of depth) and Speed (m/s): measured, and the bound
    std::string message() const;
};

class Simulation {
public:
    static Result<std::unique_ptr<Simulation>> create(const SceneConfig& scene,
                                                      const SimulationOptions& options = {});
    ~Simulation();

    // Records and submits one frame (scene.time.steps_per_frame steps); renders it when
    // `render`. Returns false once a blow-up has been detected (see blowup()).
    bool advance(bool render);
    // The next rendered frame that has finished on the GPU, in order; waits when `wait`.
    std::optional<Image> take_image(bool wait);
    // Waits for every frame in flight.
    void finish();

    const std::optional<Blowup>& blowup() const;
    int frames_submitted() const;
    double time() const;                       // simulated seconds
    // From the next frame on, every step of time.dt runs as 2^halvings steps of
    // time.dt / 2^halvings, and the particles' substeps are 2^halvings times shorter; frames
    // keep their length. 0 (the scene's own steps) to kMaxTimeRefinement. The blow-up policy
    // "halve_dt" uses it to redo a frame (docs/stability.md); a game may use it in a scene it
    // knows to be violent.
    void set_time_refinement(int halvings);
    int time_refinement() const;
    // The passes one step records (with every source active), and the render pass.
    std::vector<std::string> step_passes() const;
    std::uint32_t dispatches_per_step() const; // measured on the last recorded frame
    Profile profile(int since = 0) const;      // the profiled frames from frame `since` on
    GridSnapshot snapshot();                   // blocking
    // One grid plane between frames (blocking: waits for the frames in flight): (W+2)*(H+2)
    // floats, j-major, the border ring included (GridSnapshot's and --dump's layout). `layer`
    // picks the dye layer. Empty when the scene has no such plane.
    std::vector<float> grid_field(GridField field, int layer = 0);
    // Replaces one plane; the next frame starts from it. Solid cells are set to 0. Refused with
    // nothing changed (BadArgument, a message naming the field, the value and what is allowed):
    // no grid, no velocity field (a scene that never moves fluid) or no such layer, a size other
    // than (W+2)*(H+2), a non-finite value.
    Result<bool> set_grid_field(GridField field, int layer, std::span<const float> values);
    ParticleSnapshot particle_snapshot();      // blocking, every attribute
    std::optional<ParticleStats> particle_stats() const;
    // The statistics of the oldest retired frame not taken yet (SimulationOptions::frame_stats;
    // always empty without). Frames retire as advance() and take_image() wait for them, or at
    // finish(); take them as they come, since they are kept until taken.
    std::optional<FrameStats> take_frame_stats();
    const DeviceInfo& device() const;
    std::size_t device_bytes() const;
    std::size_t validation_messages() const;
    std::vector<std::string> validation_message_texts() const;
    const SceneConfig& scene() const;

    // --- live exchange with game logic (slosh/exchange.hpp) ---------------------------------
    // Frames the GPU may be behind the CPU: an export is this many frames old when read.
    static int frames_in_flight();
    // Harvests the frames the next advance() would wait for (never more), so their exports and
    // reports can be read before it records: the deterministic point for game logic.
    void prepare();
    // Particles. A scene without particles ignores these (empty results, false).
    void set_particle_export(const ExportRequest& request);   // from the next frame on
    const ParticleExport* particle_export() const;            // the newest harvested; null before one
    std::vector<ParticleId> add_particles(std::span<const ParticleSpawn> particles);   // kNoParticle: refused
    void edit_particles(std::span<const ParticleEdit> edits);
    void remove_particles(std::span<const ParticleId> ids);
    void push_particles(glm::vec2 center, float radius, glm::vec2 dv);
    bool move_obstacle(std::size_t index, const Obstacle& where, glm::vec2 velocity);
    std::vector<Rejection> take_particle_rejections();
    // Grid dye and velocity. Dye amounts are integrals over the region: concentration x m^2
    // (a cell of concentration c holds c h^2), the units the player's dye is counted in.
    // What will be added (<= amount: cells x h^2 x the float each gets), 0 when refused.
    double deposit_dye(int layer, const Box& region, double amount);
    std::uint64_t take_dye(int layer, const Box& region, double up_to);   // 0: refused
    std::vector<DyeTake> take_dye_reports();
    void splat(const Splat& splat);
    // --- the player (a scene with a "player": docs/player.md) ------------------------------
    const Player* player() const;   // null without one; its state after the last recorded frame
    // The next frame's inputs, instead of the scene's input timeline (a game's controller).
    void set_player_input(const PlayerInputs& inputs);
    // One record per frame stepped, in order (the player.csv rows); taken once.
    std::vector<PlayerRecord> take_player_records();
    std::string player_csv_header() const;   // "" without a player

    // Waits on the GPU so far: fence waits of the frame pipeline (one per retired frame) and
    // blocking submissions (uploads, downloads, snapshots). Tests use it to prove that the
    // exchange adds none on the hot path.
    std::uint64_t fence_waits() const;
    std::uint64_t blocking_submits() const;

private:
    struct Impl;
    explicit Simulation(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace slosh
