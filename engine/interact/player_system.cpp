#include "interact/player_system.hpp"

#include <algorithm>
#include <cmath>

#include "frame/frame.hpp"
#include "gpu/context.hpp"
#include "grid/grid_fluid.hpp"
#include "render/color.hpp"
#include "sph/particle_fluid.hpp"

namespace slosh::interact {

namespace {

// std430 PlayerDraw in kernels/render_player.comp.
struct PlayerDraw {
    float box[4];
    float dry[4];
    float held[4];
    float segments[8][4];
    float domain[2];
    float wetness, fullness, facing, squash;
    std::uint32_t n_segments, percent, hud, source;
    float time, pad0;
};
static_assert(sizeof(PlayerDraw) == 48 + 128 + 8 + 16 + 16 + 8);

struct PlayerPush {
    VkDeviceAddress image, draw;
    std::int32_t out_w, out_h;
    std::uint32_t clear, style;   // render::Style
    std::int32_t origin_x, origin_y;   // the dispatch's first pixel
    std::uint32_t parts, pad;          // 1 the sponge, 2 the HUD
};
static_assert(sizeof(PlayerPush) == 48);

// The dry sponge: a warm yellow (sRGB).
constexpr glm::vec3 kDry{0.98f, 0.80f, 0.26f};

Box to_box(const Rect& r) { return {glm::vec2(r.min), glm::vec2(r.max)}; }

glm::vec2 domain_of(const SceneConfig& scene) {
    if (scene.particles) return scene.particles->domain;
    if (scene.grid) return glm::vec2(float(scene.grid->width), float(scene.grid->height)) * scene.grid->h();
    return {1.0f, 1.0f};
}

Level level_of(const SceneConfig& scene, const PlayerScene& setup) {
    Level level = level_from_scene(scene);
    level.spouts = setup.spouts;
    return level;
}

}  // namespace

Obstacle PlayerSystem::start_box(const PlayerScene& setup) {
    const PlayerConfig& c = setup.config;
    Obstacle o;
    o.min = {float(c.start.x - 0.5 * c.width), float(c.start.y)};
    o.max = {float(c.start.x + 0.5 * c.width), float(c.start.y + c.height)};
    return o;
}

PlayerSystem::PlayerSystem(gpu::Context& ctx, const SceneConfig& scene, const PlayerScene& setup, grid::GridFluid* grid,
                           sph::ParticleFluid* particles, std::size_t sponge_obstacle)
    : ctx_(ctx),
      setup_(setup),
      grid_(grid),
      particles_(particles),
      sponge_obstacle_(sponge_obstacle),
      player_(setup.config, level_of(scene, setup), fluid_setup_from_scene(scene)),
      frame_dt_(double(scene.time.dt) * double(scene.time.steps_per_frame)),
      level_domain_(domain_of(scene)) {
    if (scene.particles) {
        particle_fluids_ = int(scene.particles->fluids.size());
        for (const FluidType& f : scene.particles->fluids) fluid_colors_.push_back(f.color);
        // The export region: the sponge, plus what fluid can cover in the frames an export
        // lags (3 m/s is far beyond a splash's speed in these scenes) and three spacings for the
        // particles' circles and the release row below.
        margin_ = 3.0 * double(scene.particles->lattice()) + 3.0 * frame_dt_ * (frame::kFramesInFlight + 1);
    }
    if (scene.grid) {
        dye_layers_ = int(scene.grid->layers.size());
        for (const DyeLayer& l : scene.grid->layers) fluid_colors_.push_back(l.color);
    }
    draw_ = gpu::Buffer(ctx, sizeof(PlayerDraw));
    render_ = std::make_unique<gpu::Kernel>(ctx, "render_player", sizeof(PlayerPush), 32, 32);
    if (particles_)
        particles_->set_export({{Attribute::Position, Attribute::Velocity, Attribute::Mass, Attribute::Fluid},
                                to_box(player_.box()), 0},
                               kPlayerOwner);
}

PlayerSystem::~PlayerSystem() = default;

std::size_t PlayerSystem::device_bytes() const { return draw_.size(); }

std::vector<PlayerRecord> PlayerSystem::take_records() { return std::exchange(records_, {}); }

void PlayerSystem::settle(int retired) {
    if (particles_)
        for (Rejection& r : particles_->take_rejections(kPlayerOwner)) rejections_.push_back(r);
    if (grid_)
        for (DyeTake& t : grid_->take_reports(kPlayerOwner)) reports_.push_back(t);
    // Only what frames up to `retired` reported: later frames may have been harvested too when
    // the caller waited, but what the player does must not depend on when it waited.
    while (!batches_.empty() && batches_.front().frame <= retired) {
        const Batch b = batches_.front();
        batches_.pop_front();
        for (auto it = rejections_.begin(); it != rejections_.end();) {
            if (it->frame == b.frame) {
                player_.refund(it->edit.id);
                it = rejections_.erase(it);
            } else {
                ++it;
            }
        }
        player_.confirm(b.id, std::uint64_t(b.frame));
    }
    for (auto it = reports_.begin(); it != reports_.end();) {
        if (it->frame <= retired) {
            if (auto q = request_of_ticket_.find(it->ticket); q != request_of_ticket_.end()) {
                player_.report_dye_absorbed(q->second, std::min(it->taken, it->requested));
                request_of_ticket_.erase(q);
            }
            it = reports_.erase(it);
        } else {
            ++it;
        }
    }
}

void PlayerSystem::record_step(frame::FrameContext& frame, const frame::Step& step) {
    if (step.index != 0) return;   // the player moves once per frame
    const int retired = frame.retired();
    settle(retired);

    // The particles as the retired frame left them (none before the first export).
    rows_.clear();
    ExportedParticles latest;
    if (particles_) {
        if (const ParticleExport* e = particles_->export_of(kPlayerOwner, retired)) {
            rows_.reserve(e->rows);
            for (std::size_t r = 0; r < e->rows; ++r)
                rows_.push_back({e->ids()[r], e->positions()[r], e->velocities()[r], e->masses()[r], e->fluids()[r]});
            latest.frame = std::uint64_t(e->frame);
        }
    }
    latest.rows = rows_;

    const PlayerInputs inputs = override_ ? *override_ : inputs_at(setup_.inputs, step.t, frame_dt_);
    override_.reset();
    const double before_spout = [&] {
        double s = 0;
        for (const Spout& sp : setup_.spouts) s += player_.spout_total(sp.fluid);
        return s;
    }();
    PlayerImports imports = player_.step(inputs, frame_dt_, latest);
    double after_spout = 0;
    for (const Spout& sp : setup_.spouts) after_spout += player_.spout_total(sp.fluid);
    from_source_ = after_spout > before_spout;
    time_ = step.t + frame_dt_;

    // The imports, applied at the start of this frame by the systems after this one.
    if (particles_) {
        std::vector<ParticleEdit> edits;
        for (const MassEdit& e : imports.edits) edits.push_back({e.id, kSetMass, {}, {}, e.mass, 0, kPlayerOwner});
        for (std::uint32_t id : imports.removals) edits.push_back({id, kRemove, {}, {}, 0.0f, 0, kPlayerOwner});
        particles_->edit(edits);
        std::vector<ParticleSpawn> spawns;
        for (const ReleasedParticle& p : imports.additions) spawns.push_back({p.x, p.v, p.mass, p.fluid});
        const std::vector<ParticleId> ids = particles_->spawn(spawns, retired);
        for (std::size_t k = 0; k < ids.size(); ++k)
            if (ids[k] == kNoParticle) player_.refund_release(imports.batch, k);
    }
    for (const DyeAbsorbRequest& q : imports.dye_absorb) {
        const std::uint64_t ticket = grid_ ? grid_->take_dye(q.layer, to_box(q.region), q.max_amount, kPlayerOwner) : 0;
        if (ticket) request_of_ticket_[ticket] = q.id;
        else player_.report_dye_absorbed(q.id, 0.0);
    }
    for (const DyeReleaseRequest& q : imports.dye_release)
        player_.report_dye_released(q.id, grid_ ? grid_->deposit_dye(q.layer, to_box(q.region), q.amount) : 0.0);
    batches_.push_back({imports.batch, frame.frame});

    // The sponge's box pushes the fluid, and the next export covers its surroundings.
    const Rect box = player_.box();
    const glm::vec2 v(player_.velocity());
    if (std::abs(v.x) > 1e-3f) facing_ = v.x > 0 ? 1.0f : -1.0f;
    if (particles_) {
        Obstacle o;
        o.min = glm::vec2(box.min);
        o.max = glm::vec2(box.max);
        particles_->move_obstacle(sponge_obstacle_, o, v);
        const glm::vec2 m{float(margin_), float(margin_)};
        particles_->set_export({{Attribute::Position, Attribute::Velocity, Attribute::Mass, Attribute::Fluid},
                                Box{glm::vec2(box.min) - m, glm::vec2(box.max) + m}, 0},
                               kPlayerOwner);
    }
    PlayerRecord record = player_.last_record();
    record.frame = std::uint64_t(frame.frame);
    records_.push_back(std::move(record));
}

void PlayerSystem::record_frame_end(frame::FrameContext& frame) {
    // What the sponge looks like this frame, for record_render().
    const Rect box = player_.box();
    PlayerDraw d{};
    d.box[0] = float(box.min.x), d.box[1] = float(box.min.y), d.box[2] = float(box.max.x), d.box[3] = float(box.max.y);
    const glm::vec4 dry = render::linear_rgba(kDry);
    for (int c = 0; c < 4; ++c) d.dry[c] = dry[c];
    const double capacity = player_.config().capacity;
    double total = 0;
    glm::dvec3 mix{0.0};
    std::uint32_t n = 0;
    auto add = [&](FluidKey key, glm::vec3 srgb, double unit) {
        const double amount = std::max(0.0, player_.held(key)) * unit;
        if (!(amount > 0)) return;
        const glm::vec4 lin = render::linear_rgba(srgb);
        mix += amount * glm::dvec3(lin.x, lin.y, lin.z);
        total += amount;
        if (n < 8) {
            for (int c = 0; c < 3; ++c) d.segments[n][c] = lin[c];
            d.segments[n][3] = float(amount / capacity);
            ++n;
        }
    };
    for (int f = 0; f < particle_fluids_; ++f)
        add({FluidSystem::Particles, f}, fluid_colors_[std::size_t(f)], 1.0);
    for (int l = 0; l < dye_layers_; ++l)
        add({FluidSystem::Grid, l}, fluid_colors_[std::size_t(particle_fluids_ + l)], player_.config().dye_unit_mass);
    if (total > 0) mix /= total;
    d.held[0] = float(mix.x), d.held[1] = float(mix.y), d.held[2] = float(mix.z), d.held[3] = total > 0 ? 1.0f : 0.0f;
    d.domain[0] = float(level_domain_.x), d.domain[1] = float(level_domain_.y);
    d.wetness = float(player_.wetness());
    d.fullness = float(player_.fullness());
    d.facing = facing_;
    d.squash = player_.crouching() ? float(player_.config().crouch_height / player_.config().height) : 1.0f;
    d.n_segments = n;
    d.percent = std::uint32_t(std::lround(std::clamp(player_.fullness(), 0.0, 1.0) * 100.0));
    d.hud = 1;
    d.source = from_source_ ? 1u : 0u;
    d.time = float(time_);
    frame.rec.update(draw_, &d, sizeof(d));
}

// Over an image, the sponge and the HUD are drawn by two dispatches over their own pixel
// rectangles: llvmpipe runs a whole shader under a mask even where every lane has returned, so
// a full-frame dispatch cost ~28 ms a frame at 768 x 384 for the few pixels that change (the
// HUD after the sponge, as in one pass; where the two meet, through one more 8-bit rounding).
// Over a clear background every pixel is written: one full dispatch.
void PlayerSystem::record_render(gpu::Recorder& rec, const render::Target& target) const {
    const int W = target.width, H = target.height;
    auto draw = [&](int x0, int y0, int x1, int y1, std::uint32_t parts) {
        x0 = std::clamp(x0, 0, W), x1 = std::clamp(x1, 0, W), y0 = std::clamp(y0, 0, H), y1 = std::clamp(y1, 0, H);
        if (x1 <= x0 || y1 <= y0) return;
        const PlayerPush p{target.image, draw_.address(), W, H, target.clear ? 1u : 0u, target.style, x0, y0, parts, 0};
        rec.dispatch(*render_, std::uint32_t(x1 - x0), std::uint32_t(y1 - y0), p);
    };
    if (target.clear) {
        draw(0, 0, W, H, 3u);
        return;
    }
    // The sponge's box in pixels (rows from the top), with two pixels' margin for its soft edge
    // and the rounding.
    const Rect b = player_.box();
    const double sx = double(W) / level_domain_.x, sy = double(H) / level_domain_.y;
    draw(int(std::floor(b.min.x * sx)) - 2, int(std::floor(double(H) - b.max.y * sy)) - 2, int(std::ceil(b.max.x * sx)) + 2,
         int(std::ceil(double(H) - b.min.y * sy)) + 2, 1u);
    // The HUD: render_player.comp's in_hud() panel lies within the top-left W/2 + 40 s by 20 s
    // pixels, s = max(1, min(W, H) / 160) its font scale.
    const int s = std::max(1, std::min(W, H) / 160);
    draw(0, 0, W / 2 + 40 * s, 20 * s, 2u);
}

}  // namespace slosh::interact
