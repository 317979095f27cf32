// slosh::Player: one frame of the sponge (docs/player.md).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "interact/geometry.hpp"
#include "interact/player_state.hpp"
#include "sph/kernels.hpp"

namespace slosh {

Level level_from_scene(const SceneConfig& scene) {
    Level level;
    level.domain = glm::dvec2(particle_domain(scene));
    if (!scene.particles && scene.grid) level.domain = glm::dvec2(scene.grid->extent());
    level.solids = scene.obstacles;   // the world's, then each system's own
    if (scene.grid) level.solids.insert(level.solids.end(), scene.grid->obstacles.begin(), scene.grid->obstacles.end());
    if (scene.particles)
        level.solids.insert(level.solids.end(), scene.particles->obstacles.begin(), scene.particles->obstacles.end());
    return level;
}

FluidSetup fluid_setup_from_scene(const SceneConfig& scene) {
    FluidSetup setup;
    if (scene.particles) {
        const ParticleConfig& p = *scene.particles;
        setup.spacing = double(p.lattice());
        // The mass the engine gives a lattice particle of each fluid (it depends on the solver's kernel).
        for (std::size_t f = 0; f < p.fluids.size(); ++f) setup.lattice_mass.push_back(sph::lattice_mass(p, int(f)));
    }
    if (scene.grid) {
        setup.dye_layers = int(scene.grid->layers.size());
        setup.cell_size = double(scene.grid->h());
    }
    return setup;
}

}  // namespace slosh

namespace slosh::interact {

namespace {

constexpr double kNegligible = 1e-9;

PlayerConfig checked(PlayerConfig config, const Level& level, const FluidSetup& fluids) {
    if (auto error = check(config, level, fluids)) throw std::invalid_argument(*error);
    return config;
}

}  // namespace

PlayerState::PlayerState(PlayerConfig config, Level level, FluidSetup fluids)
    : config_(checked(std::move(config), level, fluids)),
      level_(std::move(level)),
      fluids_(std::move(fluids)),
      body_(config_, level_),
      ledger_(fluids_, config_.dye_unit_mass),
      releaser_(config_, level_, fluids_) {
    for (double m : fluids_.lattice_mass) min_mass_.push_back(config_.min_mass_fraction * m);
    if (config_.dye_layers.empty())
        for (int l = 0; l < fluids_.dye_layers; ++l) config_.dye_layers.push_back(l);
    dye_fill_.assign(std::size_t(fluids_.dye_layers), 1.0);
    record_.held_particles.assign(fluids_.lattice_mass.size(), 0.0);
    record_.held_dye.assign(std::size_t(fluids_.dye_layers), 0.0);
    record_.position = body_.feet();
    record_.mass = mass();
    record_.wetness = wetness();
}

double PlayerState::fullness() const { return std::clamp(ledger_.held_mass() / config_.capacity, 0.0, 1.0); }

PlayerImports PlayerState::step(const PlayerInputs& inputs, double dt, const ExportedParticles& latest) {
    if (!(dt > 0.0 && dt <= 1.0)) throw std::invalid_argument("player step: dt " + std::to_string(dt) + " is outside (0, 1] s");
    if (!std::isfinite(inputs.move)) throw std::invalid_argument("player step: move is not a finite number");
    PlayerImports out;
    out.batch = frame_;
    shadow_.catch_up(latest.frame);
    body_.step(inputs, dt, fullness());
    if (inputs.release) {
        release(out, dt, latest);
    } else {
        releaser_.forgive();
        if (inputs.absorb) absorb(out, dt, latest);
    }
    export_seen_[frame_] = latest.frame;
    const std::uint64_t memory = std::max<std::uint64_t>(std::uint64_t(config_.release_memory_frames), lag_frames_ + 2);
    releaser_.forget_before(frame_, memory);
    finish_record(dt);
    ++frame_;
    return out;
}

// ---- absorbing -----------------------------------------------------------------------------

void PlayerState::absorb(PlayerImports& out, double dt, const ExportedParticles& latest) {
    const Rect box = body_.box();
    double budget = config_.absorb_rate * dt;
    budget -= absorb_particles(out, box, budget, latest);
    budget -= fill_from_spout(box, std::max(budget, 0.0));
    request_dye(out, box, std::max(budget, 0.0));
}

// The overlapped particles with the mass the shadow trusts, in id order.
std::vector<Candidate> PlayerState::candidates(const Rect& box, const ExportedParticles& latest) const {
    std::vector<Candidate> out;
    for (const ParticleRow& row : latest.rows) {
        if (row.fluid >= fluids_.lattice_mass.size())
            throw std::invalid_argument("export of frame " + std::to_string(latest.frame) + ": particle " +
                                        std::to_string(row.id) + " has fluid " + std::to_string(row.fluid) +
                                        ", the scene has " + std::to_string(fluids_.lattice_mass.size()));
        const std::optional<float> mass = shadow_.mass_of(row);
        if (!mass) continue;
        const double r = particle_radius(*mass, fluids_.lattice_mass[row.fluid], fluids_.spacing);
        if (box_overlaps_circle(box, glm::dvec2(row.x), r)) out.push_back({row.id, row.fluid, *mass});
    }
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.id < b.id; });
    for (std::size_t i = 1; i < out.size(); ++i)
        if (out[i].id == out[i - 1].id)
            throw std::invalid_argument("export of frame " + std::to_string(latest.frame) + ": particle id " +
                                        std::to_string(out[i].id) + " appears twice");
    return out;
}

double PlayerState::absorb_particles(PlayerImports& out, const Rect& box, double budget, const ExportedParticles& latest) {
    if (fluids_.lattice_mass.empty()) return 0.0;
    const std::vector<Candidate> near = candidates(box, latest);
    const double room = config_.capacity - ledger_.capacity_use();
    double taken = 0.0;
    for (const Take& t : split_absorption(near, budget, room, min_mass_)) {
        if (t.removed) {
            out.removals.push_back(t.id);
            shadow_.set_removed(t.id, out.batch);
        } else {
            out.edits.push_back({t.id, t.new_mass});
            shadow_.set_mass(t.id, t.new_mass, out.batch);
        }
        ledger_.add_take(out.batch, t.id, {FluidSystem::Particles, int(t.fluid)}, t.amount);
        taken += t.amount;
    }
    next_.absorbed_particles = taken;
    return taken;
}

double PlayerState::fill_from_spout(const Rect& box, double budget) {
    const auto spout = std::find_if(level_.spouts.begin(), level_.spouts.end(),
                                    [&](const Spout& s) { return boxes_overlap(box, s.trigger); });
    if (spout == level_.spouts.end()) return 0.0;
    const double amount = std::min(budget, config_.capacity - ledger_.capacity_use());
    if (!(amount > 0.0)) return 0.0;
    ledger_.add_spout(spout->fluid, amount / ledger_.weight(spout->fluid));
    next_.spout = amount;
    return amount;
}

// One request per soaked layer. The frame's amount is split by how full each layer's latest
// answer came back, so a layer the region lacks asks for little and the others get the rest;
// never nothing, so a layer that turns up is found again.
void PlayerState::request_dye(PlayerImports& out, const Rect& box, double budget) {
    if (config_.dye_layers.empty()) return;
    const double amount = std::min(budget, config_.capacity - ledger_.capacity_use());  // kg
    const Rect region = intersection(box, {{0.0, 0.0}, level_.domain});
    // Room below a billionth of the capacity counts as full: no crumbs of requests every frame.
    if (!(amount > kNegligible * config_.capacity) || region.empty()) return;
    constexpr double kLeastWeight = 0.05;
    const auto weight = [&](int layer) { return std::max(kLeastWeight, dye_fill_[std::size_t(layer)]); };
    double weights = 0.0;
    for (int layer : config_.dye_layers) weights += weight(layer);
    for (int layer : config_.dye_layers) {
        const double max_amount = amount * (weight(layer) / weights) / config_.dye_unit_mass;
        if (!(max_amount > 0.0)) continue;
        DyeAbsorbRequest request{next_request_++, region, layer, max_amount};
        ledger_.add_dye_absorb(request.id, layer, max_amount);
        dye_asked_layer_[request.id] = layer;
        out.dye_absorb.push_back(request);
    }
}

// ---- releasing -----------------------------------------------------------------------------

void PlayerState::release(PlayerImports& out, double dt, const ExportedParticles& latest) {
    std::vector<double> releasable_mass;
    double total = 0.0;
    for (FluidKey key : ledger_.keys()) {
        releasable_mass.push_back(ledger_.weight(key) * ledger_.releasable(key));
        total += releasable_mass.back();
    }
    const double amount = std::min(config_.release_rate * dt, total);
    if (!(amount > 0.0)) return;
    // Each fluid in proportion to its share; letting everything go empties each exactly.
    const bool everything = amount >= total;
    const std::vector<FluidKey> keys = ledger_.keys();
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (!(releasable_mass[i] > 0.0)) continue;
        const double share = everything ? releasable_mass[i] : amount * (releasable_mass[i] / total);  // kg
        if (keys[i].system == FluidSystem::Particles) {
            releaser_.owe(std::uint32_t(keys[i].index), share, share);
        } else {
            const double units = ledger_.releasable(keys[i]);
            release_dye(out, keys[i].index, everything ? units : std::min(share / config_.dye_unit_mass, units));
        }
    }
    release_particles(out, latest, dt);
}

void PlayerState::release_particles(PlayerImports& out, const ExportedParticles& latest, double dt) {
    if (fluids_.lattice_mass.empty()) return;
    const Rect box = body_.box();
    std::vector<double> releasable;
    for (std::size_t f = 0; f < fluids_.lattice_mass.size(); ++f)
        releasable.push_back(ledger_.releasable({FluidSystem::Particles, int(f)}));
    // The export is seen `lag` frames before these particles land; releases of the last frames
    // the export cannot show yet are remembered by the releaser.
    const std::vector<KnownParticle> known = releaser_.nearby(box, latest, double(lag_frames_) * dt);
    out.additions = releaser_.emit(box, body_.velocity(), releasable, known, frame_, dt);
    for (std::size_t i = 0; i < out.additions.size(); ++i) {
        const ReleasedParticle& p = out.additions[i];
        ledger_.add_release(out.batch, i, {FluidSystem::Particles, int(p.fluid)}, double(p.mass));
        next_.released_particles += double(p.mass);
    }
}

// The band of `depth` under the box inside the domain; for a sponge on the floor, the band just
// above its feet.
Rect PlayerState::below(const Rect& box, double depth) const {
    const Rect domain{{0.0, 0.0}, level_.domain};
    const Rect under = intersection({{box.min.x, box.min.y - depth}, {box.max.x, box.min.y}}, domain);
    if (!under.empty()) return under;
    return intersection({{box.min.x, box.min.y}, {box.max.x, box.min.y + depth}}, domain);
}

void PlayerState::release_dye(PlayerImports& out, int layer, double amount) {
    const Rect region = below(body_.box(), 2.0 * fluids_.cell_size);
    if (!(amount > 0.0) || region.empty()) return;
    DyeReleaseRequest request{next_request_++, region, layer, amount};
    ledger_.add_dye_release(request.id, layer, amount);
    out.dye_release.push_back(request);
}

// ---- the engine's answers ------------------------------------------------------------------

void PlayerState::confirm(std::uint64_t batch, std::uint64_t applied_frame) {
    ledger_.confirm(batch);
    shadow_.confirm(batch, applied_frame);
    const auto seen = export_seen_.find(batch);
    if (seen != export_seen_.end() && applied_frame >= seen->second)
        lag_frames_ = std::max<std::uint64_t>(1, applied_frame - seen->second);
    export_seen_.erase(export_seen_.begin(), export_seen_.upper_bound(batch));
}

double PlayerState::refund(std::uint32_t id) {
    const double amount = ledger_.refund_takes(id);
    shadow_.mark_dead(id);
    next_.refunded_particles += amount;
    return amount;
}

double PlayerState::refund_release(std::uint64_t batch, std::size_t index) {
    const double amount = ledger_.refund_release(batch, index);
    next_.refunded_particles += amount;
    return amount;
}

void PlayerState::report_dye_absorbed(std::uint64_t request, double taken) {
    const double asked = ledger_.settle_dye_absorb(request, taken);
    const auto layer = dye_asked_layer_.find(request);
    dye_fill_[std::size_t(layer->second)] = taken / asked;
    dye_asked_layer_.erase(layer);
    next_.absorbed_dye += taken;
}

void PlayerState::report_dye_released(std::uint64_t request, double added) {
    next_.released_dye += ledger_.settle_dye_release(request, added);
}

// ---- the record ----------------------------------------------------------------------------

void PlayerState::finish_record(double dt) {
    time_ += dt;
    PlayerRecord& r = next_;
    r.frame = frame_;
    r.time = time_;
    r.position = body_.feet();
    r.velocity = body_.velocity();
    r.grounded = body_.grounded();
    r.crouching = body_.crouching();
    r.held_particles.clear();
    r.held_dye.clear();
    for (FluidKey key : ledger_.keys())
        (key.system == FluidSystem::Particles ? r.held_particles : r.held_dye).push_back(ledger_.held(key));
    r.fullness = fullness();
    r.mass = mass();
    r.wetness = wetness();
    record_ = std::move(next_);
    next_ = PlayerRecord{};
}

}  // namespace slosh::interact

// ---- slosh::Player -------------------------------------------------------------------------

namespace slosh {

Player::Player(PlayerConfig config, Level level, FluidSetup fluids)
    : state_(std::make_unique<interact::PlayerState>(std::move(config), std::move(level), std::move(fluids))) {}
Player::~Player() = default;
Player::Player(Player&&) noexcept = default;
Player& Player::operator=(Player&&) noexcept = default;

PlayerImports Player::step(const PlayerInputs& inputs, double dt, const ExportedParticles& latest) {
    return state_->step(inputs, dt, latest);
}
void Player::confirm(std::uint64_t batch, std::uint64_t applied_frame) { state_->confirm(batch, applied_frame); }
double Player::refund(std::uint32_t id) { return state_->refund(id); }
double Player::refund_release(std::uint64_t batch, std::size_t index) { return state_->refund_release(batch, index); }
void Player::report_dye_absorbed(std::uint64_t request, double taken) { state_->report_dye_absorbed(request, taken); }
void Player::report_dye_released(std::uint64_t request, double added) { state_->report_dye_released(request, added); }

const PlayerConfig& Player::config() const { return state_->config(); }
Rect Player::box() const { return state_->body().box(); }
glm::dvec2 Player::position() const { return state_->body().feet(); }
glm::dvec2 Player::velocity() const { return state_->body().velocity(); }
bool Player::grounded() const { return state_->body().grounded(); }
bool Player::crouching() const { return state_->body().crouching(); }
double Player::held(FluidKey key) const { return state_->ledger().held(key); }
double Player::held_mass() const { return state_->ledger().held_mass(); }
double Player::fullness() const { return state_->fullness(); }
double Player::mass() const { return state_->mass(); }
double Player::wetness() const { return state_->wetness(); }
double Player::spout_total(FluidKey key) const { return state_->ledger().spout_total(key); }
const PlayerRecord& Player::last_record() const { return state_->last_record(); }

}  // namespace slosh
