#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Import: writes new particles (from emitters and from the host) into the structure-of-arrays
// buffers at their slots, with their stable ids; the rest volume V0 = m / rho0 and the
// incompressible solvers' state start at rest (theta 1, kappa 0) where they are allocated.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
// The incompressible solvers' state buffers exist (Müller's mode allocates none of them);
// dfsph's kappa_v, and pred (pbf; dfsph and wcsph with surface tension), where allocated.
layout(constant_id = 2) const bool SOLVER_STATE = true;
layout(constant_id = 3) const bool KAPPA_V = true;
layout(constant_id = 4) const bool PRED = true;
struct Record { vec2 x; vec2 v; float m; uint fluid; uint slot; uint id; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Records { Record r[]; };
layout(push_constant) uniform Push {
    SPH_HEADER
    Records records;   // 'count' of them
} pc;
#include "sph.glsl"

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    Record r = pc.records.r[k];
    uint i = r.slot;
    pc.sys.pos.v[i] = r.x;
    pc.sys.vel.v[i] = r.v;
    pc.sys.acc.v[i] = vec2(0.0);
    pc.sys.mass.v[i] = r.m;
    pc.sys.fluid.v[i] = r.fluid;
    pc.sys.density.v[i] = pc.sys.fluids.f[r.fluid].rest_density;
    pc.sys.pressure.v[i] = 0.0;
    pc.sys.id.v[i] = r.id;
    if (SOLVER_STATE) {
        pc.sys.volume.v[i] = r.m / pc.sys.fluids.f[r.fluid].rest_density;
        pc.sys.theta.v[i] = 1.0;
        pc.sys.kappa.v[i] = 0.0;
        if (KAPPA_V) pc.sys.kappa_v.v[i] = 0.0;
        if (PRED) pc.sys.pred.v[i] = r.x;
        pc.sys.dv_wall.v[i] = vec2(0.0);
    }
    pc.sys.slot_of.v[r.id & ID_INDEX_MASK] = i;
}
