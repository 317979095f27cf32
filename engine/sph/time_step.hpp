#pragma once
// The adaptive substep rule (docs/kernels.md "Time step").
#include "slosh/scene.hpp"

namespace slosh::sph {

// The most substeps one step runs is slosh::kMaxSubsteps (scene.hpp): a step whose adaptive
// rule asks for more runs that many (each longer than the rule allows) and is counted and
// reported, never silently.

// The substep size the adaptive rule allows for the fastest particle `max_speed` and the
// largest acceleration `max_accel`: min(λ h/(c_max + |v|_max), 0.125 h² ρ_self / max μ,
// 0.25 √(h/|a|_max)), with ρ_self = m W(0) the smallest density a particle can have.
double adaptive_dt(const ParticleConfig& cfg, double max_speed, double max_accel);

}  // namespace slosh::sph
