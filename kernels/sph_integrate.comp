#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Semi-implicit Euler, then obstacles and walls (signed distances, skin b, restitution and
// friction), kill zones; records max |v| and |a| for the adaptive time step.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

// The velocity after contact with a surface of unit normal n moving at `wall`: only a
// particle approaching it (relative velocity u = v - wall, u.n < 0) changes,
// u <- (1 - friction) u_t - restitution u_n.
vec2 respond(vec2 v, vec2 n, vec2 wall) {
    vec2 u = v - wall;
    float un = dot(u, n);
    if (un >= 0.0) return v;
    vec2 ut = u - un * n;
    return wall + (1.0 - pc.sys.friction) * ut - pc.sys.restitution * un * n;
}

// Potential per unit mass (the monitor's, kernels/sph_solver.glsl).
float potential(vec2 x) { return -dot(pc.sys.gravity, x) + pc.sys.phi0; }

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 a = pc.sys.acc.v[i];
    vec2 v = pc.sys.vel.v[i] + pc.dt * a;
    vec2 x = pc.sys.pos.v[i] + pc.dt * v;
    float work = 0.0;
    for (uint k = 0u; k < pc.sys.n_solids; ++k) {
        vec2 n;
        Solid s = pc.sys.solids.s[k];
        float dist = solid_distance(s, x, n);
        if (dist < pc.sys.skin) {
            x += (pc.sys.skin - dist) * n;   // onto the skin
            vec2 before = v;
            v = respond(v, n, s.velocity);
            work += pc.sys.mass.v[i] * dot(v - before, s.velocity);   // a moving solid's work (monitor)
        }
    }
    // Domain walls last, so no particle ever leaves the box.
    vec2 lo = vec2(pc.sys.skin), hi = pc.sys.domain - pc.sys.skin;
    if (x.x < lo.x) v = respond(v, vec2(1.0, 0.0), vec2(0.0));
    if (x.x > hi.x) v = respond(v, vec2(-1.0, 0.0), vec2(0.0));
    if (x.y < lo.y) v = respond(v, vec2(0.0, 1.0), vec2(0.0));
    if (x.y > hi.y) v = respond(v, vec2(0.0, -1.0), vec2(0.0));
    x = clamp(x, lo, hi);
    pc.sys.pos.v[i] = x;
    pc.sys.vel.v[i] = v;
    if (work != 0.0) pc.sys.work.v[i] += work;
    check_finite(x.x + x.y + v.x + v.y);
    // A particle that crossed more than its kernel radius in one substep has outrun every
    // neighbour it should have felt: the time step is beyond the CFL condition (the adaptive
    // rule keeps |v| dt < 0.4 h), and the flow is unstable even while its values stay finite.
    // Counted in the first pass that flags any (passes run in tag order): the count is of
    // particles, not of particle-substeps.
    if (length(v) * pc.dt > pc.sys.h) {
        uint first = atomicMin(pc.status.unstable_tag, pc.tag);
        if (first >= pc.tag) atomicAdd(pc.status.unstable_count, 1u);
    }
    atomicMax(pc.stats.max_speed, floatBitsToUint(length(v)));
    atomicMax(pc.stats.max_accel, floatBitsToUint(length(a)));
    float g = length(pc.sys.gravity);
    if (g > 0.0) {
        float height = potential(x) / g;
        atomicMax(pc.stats.max_height, floatBitsToUint(max(height, 0.0)));
        atomicMax(pc.stats.max_depth, floatBitsToUint(max(pc.sys.h_domain - height, 0.0)));
    }
    for (uint k = 0u; k < pc.sys.n_kill; ++k) {
        vec4 b = pc.sys.kill.b[k];
        if (all(greaterThanEqual(x, b.xy)) && all(lessThanEqual(x, b.zw))) {
            float m = pc.sys.mass.v[i];
            pc.sys.sink.v[i] += m * (0.5 * dot(v, v) + potential(x));   // what the sink removed (monitor)
            pc.sys.mass.v[i] = 0.0;
            uint id = pc.sys.id.v[i];
            pc.sys.id.v[i] = NO_PARTICLE;
            uint slot = atomicAdd(pc.stats.killed, 1u);
            if (slot < pc.extra) {
                pc.stats.killed_index[2u * slot] = i;
                pc.stats.killed_index[2u * slot + 1u] = id;
            }
            break;
        }
    }
}
