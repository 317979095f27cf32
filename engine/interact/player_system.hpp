#pragma once
// The sponge as a third system of the frame pipeline (frame/system.hpp), beside the grid and
// the particles: once per frame, before they record their steps, it reads what the retired
// frame exported and reported, steps the player (slosh::Player, docs/player.md) with the
// frame's inputs, and queues the player's imports with the fluids through the same exchange
// the game uses (owner kPlayerOwner: its exports, rejections and reports are its own). It
// moves its own kinematic obstacle in the particle system (the sponge pushes the fluid), and
// draws the sponge and the HUD on top of the fluids.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "frame/system.hpp"
#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "slosh/exchange.hpp"
#include "slosh/player.hpp"
#include "slosh/scene.hpp"

namespace slosh::gpu { class Context; }
namespace slosh::grid { class GridFluid; }
namespace slosh::sph { class ParticleFluid; }

namespace slosh::interact {

// The exchange owner of the player's exports, edits and dye requests.
inline constexpr std::uint32_t kPlayerOwner = 1;

class PlayerSystem final : public frame::System {
public:
    // `sponge_obstacle`: the index of the sponge's box among the particle system's obstacles
    // (Simulation::create appends it), unused without particles.
    PlayerSystem(gpu::Context& ctx, const SceneConfig& scene, const PlayerScene& setup, grid::GridFluid* grid,
                 sph::ParticleFluid* particles, std::size_t sponge_obstacle);
    ~PlayerSystem() override;

    // The box the sponge starts in, for the particle system's obstacle list.
    static Obstacle start_box(const PlayerScene& setup);

    // --- the solver contract ---
    std::string_view name() const override { return "player"; }
    void record_step(frame::FrameContext& frame, const frame::Step& step) override;
    void record_frame_end(frame::FrameContext& frame) override;
    render::Layer layer() const override { return render::Layer::Player; }
    void record_render(gpu::Recorder& rec, const render::Target& target) const override;
    std::vector<std::string_view> step_passes() override { return {}; }   // it dispatches nothing per step
    std::size_t device_bytes() const override;

    // --- the game's hands on it ---
    // The inputs of the next frame, instead of the timeline's.
    void set_input(const PlayerInputs& inputs) { override_ = inputs; }
    const Player& player() const { return player_; }
    // One record per frame stepped so far, in order; taken once.
    std::vector<PlayerRecord> take_records();
    int particle_fluids() const { return particle_fluids_; }
    int dye_layers() const { return dye_layers_; }

private:
    void settle(int retired);   // refunds, confirms and dye reports of frames up to `retired`

    gpu::Context& ctx_;
    PlayerScene setup_;
    grid::GridFluid* grid_;
    sph::ParticleFluid* particles_;
    std::size_t sponge_obstacle_;
    Player player_;
    double frame_dt_;
    glm::vec2 level_domain_;
    int particle_fluids_ = 0, dye_layers_ = 0;
    double margin_ = 0;                       // of the export region around the sponge, m
    std::vector<glm::vec3> fluid_colors_;     // sRGB: particle fluids, then dye layers
    std::optional<PlayerInputs> override_;
    std::vector<ParticleRow> rows_;
    struct Batch {
        std::uint64_t id;
        int frame;   // applied at the start of this frame
    };
    std::deque<Batch> batches_;
    std::deque<Rejection> rejections_;
    std::deque<DyeTake> reports_;
    std::map<std::uint64_t, std::uint64_t> request_of_ticket_;
    std::vector<PlayerRecord> records_;
    float facing_ = 1.0f;
    bool from_source_ = false;
    double time_ = 0;
    gpu::Buffer draw_;
    std::unique_ptr<gpu::Kernel> render_;
};

}  // namespace slosh::interact
