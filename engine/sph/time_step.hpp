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

namespace slosh::sph {

// The step rules of the incompressible solvers (docs/stability.md), for the fastest particle
// `max_speed`, the largest acceleration `max_accel` (wcsph) and the fluid's depth `depth`
// along gravity, with the physical viscosity's rule 0.125 h² ρ_self / max μ where a fluid has
// viscosity (ρ_self = ρ0 V0 W(0), the smallest density a particle can have):
//   dfsph, pbf: C s / max(|v|max, sqrt(|g| D))                 (C = cfg.courant_number())
//   wcsph:      min(0.2 h / (c0 + |v|max), 0.25 sqrt(h / |a|max))
// and, where a fluid has surface tension sigma, the capillary rule 0.2 sqrt(rho0 s³ / (2 π sigma))
// (Brackbill et al. 1992's, 5x stricter for the cohesion's pair springs).
double solver_dt(const ParticleConfig& cfg, double max_speed, double max_accel, double depth, double c0);

// wcsph's speed of sound: cfg.sound_speed, or 10 x the expected peak speed
// sqrt(v_src² + 2 |g| fill_height) (Monaghan 1994: at most ~1 % density variation).
double wcsph_sound_speed(const ParticleConfig& cfg, double v_src, double fill_height);

}  // namespace slosh::sph
