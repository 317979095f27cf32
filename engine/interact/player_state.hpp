#pragma once
// The state behind slosh::Player: a body, a ledger, the shadow of edits in flight and a
// releaser, stepped together once per frame (docs/player.md).
#include <cstdint>
#include <map>

#include "interact/absorb.hpp"
#include "interact/body.hpp"
#include "interact/ledger.hpp"
#include "interact/release.hpp"
#include "slosh/player.hpp"

namespace slosh::interact {

class PlayerState {
public:
    PlayerState(PlayerConfig config, Level level, FluidSetup fluids);

    PlayerImports step(const PlayerInputs& inputs, double dt, const ExportedParticles& latest);
    void confirm(std::uint64_t batch, std::uint64_t applied_frame);
    double refund(std::uint32_t id);
    double refund_release(std::uint64_t batch, std::size_t index);
    void report_dye_absorbed(std::uint64_t request, double taken);
    void report_dye_released(std::uint64_t request, double added);

    double fullness() const;
    double wetness() const { return evaluate(config_.wetness_curve, fullness()); }
    double mass() const { return config_.dry_mass + ledger_.held_mass(); }

    const PlayerConfig& config() const { return config_; }
    const Body& body() const { return body_; }
    const Ledger& ledger() const { return ledger_; }
    const Shadow& shadow() const { return shadow_; }
    const PlayerRecord& last_record() const { return record_; }
    std::uint64_t lag_frames() const { return lag_frames_; }

private:
    void absorb(PlayerImports& out, double dt, const ExportedParticles& latest);
    std::vector<Candidate> candidates(const Rect& box, const ExportedParticles& latest) const;
    double absorb_particles(PlayerImports& out, const Rect& box, double budget, const ExportedParticles& latest);
    double fill_from_spout(const Rect& box, double budget);
    void request_dye(PlayerImports& out, const Rect& box, double budget);
    void release(PlayerImports& out, double dt, const ExportedParticles& latest);
    void release_particles(PlayerImports& out, const ExportedParticles& latest, double dt);
    void release_dye(PlayerImports& out, int layer, double amount);
    Rect below(const Rect& box, double depth) const;
    void finish_record(double dt);

    PlayerConfig config_;
    Level level_;
    FluidSetup fluids_;
    Body body_;
    Ledger ledger_;
    Shadow shadow_;
    Releaser releaser_;
    std::vector<double> min_mass_;  // kg per particle fluid
    std::vector<double> dye_fill_;  // per layer: taken / asked of its latest answered request
    std::map<std::uint64_t, int> dye_asked_layer_;  // pending absorb request -> its layer

    std::uint64_t frame_ = 0;
    double time_ = 0.0;
    std::uint64_t next_request_ = 1;
    std::map<std::uint64_t, std::uint64_t> export_seen_;  // batch -> the export frame its step saw
    std::uint64_t lag_frames_ = 3;  // export frame to application frame, learned at confirm

    PlayerRecord record_;
    PlayerRecord next_;  // what this frame did so far (refunds and reports arrive between steps)
};

}  // namespace slosh::interact
