#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Edit: applies the host's writes to given particles (by stable id) at the start of a frame:
// set position, velocity, mass or fluid, or remove the particle. An edit whose particle no
// longer lives (killed or removed since the host saw it) is rejected: its index goes to the
// rejection list, so the host can undo its bookkeeping. A removed particle's slot joins the
// frame's kill list and is reused once the frame has retired.
// An edit that raises a particle's rest volume V = m / rho0 (mass or fluid) in place makes the
// fluid around it expand by the added volume, which lifts the fluid above it to the surface:
// the work rho0 g dV (phi_s - phi(x)) >= 0 (docs/stability.md "Raised masses") joins the
// monitor's budget through the particle's work, phi_s = the highest particle's potential at the
// measure before the host's writes (sys.monitor[2], sph_sum_energy.comp) + |g| s / 2 (the free
// surface lies half a spacing above the top row).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
// The incompressible solvers' rest volumes exist (Müller's mode allocates none).
layout(constant_id = 2) const bool SOLVER_STATE = true;
struct Edit { vec2 x; vec2 v; float m; uint fluid; uint id; uint set; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Edits { Edit e[]; };
layout(push_constant) uniform Push {
    SPH_HEADER
    Edits edits;        // 'count' of them
    Uints rejected;     // [0]: how many; then their indices
} pc;
#include "sph.glsl"

const uint SET_POSITION = 1u, SET_VELOCITY = 2u, SET_MASS = 4u, SET_FLUID = 8u, REMOVE = 16u;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    Edit e = pc.edits.e[k];
    uint i = e.id == NO_PARTICLE ? NO_PARTICLE : pc.sys.slot_of.v[e.id & ID_INDEX_MASK];
    if (i == NO_PARTICLE || pc.sys.id.v[i] != e.id || pc.sys.mass.v[i] <= 0.0) {
        pc.rejected.v[1u + atomicAdd(pc.rejected.v[0], 1u)] = k;
        return;
    }
    if ((e.set & REMOVE) != 0u) {
        pc.sys.mass.v[i] = 0.0;
        pc.sys.id.v[i] = NO_PARTICLE;
        uint slot = atomicAdd(pc.stats.killed, 1u);
        if (slot < pc.extra) {
            pc.stats.killed_index[2u * slot] = i;
            pc.stats.killed_index[2u * slot + 1u] = e.id;
        }
        return;
    }
    float m_old = pc.sys.mass.v[i];
    float V_old = m_old / pc.sys.fluids.f[pc.sys.fluid.v[i]].rest_density;
    if ((e.set & SET_POSITION) != 0u) pc.sys.pos.v[i] = e.x;
    if ((e.set & SET_VELOCITY) != 0u) pc.sys.vel.v[i] = e.v;
    if ((e.set & SET_MASS) != 0u) pc.sys.mass.v[i] = e.m;
    if ((e.set & SET_FLUID) != 0u) pc.sys.fluid.v[i] = e.fluid;
    // The rest volume follows the mass and the fluid (the sponge thins particles in place).
    if ((e.set & (SET_MASS | SET_FLUID)) != 0u) {
        float rho0 = pc.sys.fluids.f[pc.sys.fluid.v[i]].rest_density;
        float V = pc.sys.mass.v[i] / rho0;
        if (SOLVER_STATE) pc.sys.volume.v[i] = V;
        if (V > V_old) {
            float phi_s = uintBitsToFloat(pc.sys.monitor.v[2]) + 0.5 * length(pc.sys.gravity) * pc.sys.spacing;
            float phi = -dot(pc.sys.gravity, pc.sys.pos.v[i]) + pc.sys.phi0;
            pc.sys.work.v[i] += rho0 * (V - V_old) * max(phi_s - phi, 0.0);
        }
    }
    check_finite(e.x.x + e.x.y + e.v.x + e.v.y + e.m);
}
