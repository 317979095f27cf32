#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Reorder by cell (memory locality for the neighbour passes), in three steps:
//   extra = 0 ("reorder"): the live flag of each slot into live_slot (the prefix sum's input);
//   [the prefix sum: rank = exclusive scan of the flags]
//   extra = 1: each live slot's place among the live slots: live_slot[rank[i]] = i;
//   extra = 2: the k-th live particle in cell order (sorted[k], from this substep's bin) moves
//        to the k-th live slot, live_slot[k], through the scratch arrays (the host copies them
//        back): every per-particle array moves with it, the id -> slot map follows, and
//        sorted[k] names the new slot, so the neighbour grid stays valid.
// Dead slots stay where they are (the host reuses them by slot); live ones only trade places.
// pred and kappa_v move only where the solver allocates them (PRED, KAPPA_V: their targets
// and buffers are 0 otherwise, never touched).
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool PRED = true;      // pbf; dfsph, wcsph with surface tension
layout(constant_id = 3) const bool KAPPA_V = true;   // dfsph
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Targets {
    Vec2s pos; Vec2s vel; Vec2s acc; Vec2s pred; Vec2s dv_wall;
    Floats mass; Uints fluid; Floats density; Floats pressure; Uints id;
    Floats volume; Floats theta; Floats kappa; Floats kappa_v;
};
layout(push_constant) uniform Push { SPH_HEADER Targets t; } pc;
#include "sph.glsl"

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    if (pc.extra == 0u) {
        pc.sys.live_slot.v[k] = pc.sys.mass.v[k] > 0.0 ? 1u : 0u;
        return;
    }
    if (pc.extra == 1u) {
        if (pc.sys.mass.v[k] > 0.0) pc.sys.live_slot.v[pc.sys.rank.v[k]] = k;
        return;
    }
    uint last = pc.count - 1u;
    uint live = pc.sys.rank.v[last] + (pc.sys.mass.v[last] > 0.0 ? 1u : 0u);
    uint dst = pc.sys.live_slot.v[k], src = pc.sys.sorted.v[k];
    {
        // A dead slot keeps its (dead) values.
        if (pc.sys.mass.v[k] <= 0.0) {
            pc.t.mass.v[k] = 0.0;
            pc.t.id.v[k] = pc.sys.id.v[k];
            pc.t.pos.v[k] = pc.sys.pos.v[k];
            pc.t.vel.v[k] = vec2(0.0);
            pc.t.acc.v[k] = vec2(0.0);
            if (PRED) pc.t.pred.v[k] = pc.sys.pos.v[k];
            pc.t.dv_wall.v[k] = vec2(0.0);
            pc.t.fluid.v[k] = pc.sys.fluid.v[k];
            pc.t.density.v[k] = 0.0;
            pc.t.pressure.v[k] = 0.0;
            pc.t.volume.v[k] = 0.0;
            pc.t.theta.v[k] = 0.0;
            pc.t.kappa.v[k] = 0.0;
            if (KAPPA_V) pc.t.kappa_v.v[k] = 0.0;
        }
    }
    if (k < live) {
        pc.t.pos.v[dst] = pc.sys.pos.v[src];
        pc.t.vel.v[dst] = pc.sys.vel.v[src];
        pc.t.acc.v[dst] = pc.sys.acc.v[src];
        if (PRED) pc.t.pred.v[dst] = pc.sys.pred.v[src];
        pc.t.dv_wall.v[dst] = pc.sys.dv_wall.v[src];
        pc.t.mass.v[dst] = pc.sys.mass.v[src];
        pc.t.fluid.v[dst] = pc.sys.fluid.v[src];
        pc.t.density.v[dst] = pc.sys.density.v[src];
        pc.t.pressure.v[dst] = pc.sys.pressure.v[src];
        pc.t.volume.v[dst] = pc.sys.volume.v[src];
        pc.t.theta.v[dst] = pc.sys.theta.v[src];
        pc.t.kappa.v[dst] = pc.sys.kappa.v[src];
        if (KAPPA_V) pc.t.kappa_v.v[dst] = pc.sys.kappa_v.v[src];
        uint id = pc.sys.id.v[src];
        pc.t.id.v[dst] = id;
        pc.sys.slot_of.v[id & ID_INDEX_MASK] = dst;
        pc.sys.sorted.v[k] = dst;
    }
}
