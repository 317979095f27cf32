#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Export of a region of interest: every live particle inside the box takes a row (an atomic
// counter; the host sorts the rows by id, so the result does not depend on the order) and
// writes the requested attributes into their columns of a host-visible buffer. Rows past
// max_rows are counted but not written.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push {
    SPH_HEADER
    Uints out_words;    // [0]: rows that matched; columns start at word 4
    vec4 region;        // min.xy, max.xy
    uint mask;          // bit a: attribute a (engine/include/slosh/exchange.hpp Attribute)
    uint max_rows;
    uint column[8];     // first word of each attribute's column
} pc;
#include "sph.glsl"

const uint A_ID = 0u, A_POSITION = 1u, A_VELOCITY = 2u, A_ACCELERATION = 3u, A_MASS = 4u, A_FLUID = 5u,
           A_DENSITY = 6u, A_PRESSURE = 7u;

bool wants(uint a) { return (pc.mask & (1u << a)) != 0u; }
void put1(uint a, uint row, uint word) { pc.out_words.v[pc.column[a] + row] = word; }
void put2(uint a, uint row, vec2 value) {
    pc.out_words.v[pc.column[a] + 2u * row] = floatBitsToUint(value.x);
    pc.out_words.v[pc.column[a] + 2u * row + 1u] = floatBitsToUint(value.y);
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 x = pc.sys.pos.v[i];
    if (any(lessThan(x, pc.region.xy)) || any(greaterThan(x, pc.region.zw))) return;
    uint row = atomicAdd(pc.out_words.v[0], 1u);
    if (row >= pc.max_rows) return;
    put1(A_ID, row, pc.sys.id.v[i]);
    if (wants(A_POSITION)) put2(A_POSITION, row, x);
    if (wants(A_VELOCITY)) put2(A_VELOCITY, row, pc.sys.vel.v[i]);
    if (wants(A_ACCELERATION)) put2(A_ACCELERATION, row, pc.sys.acc.v[i]);
    if (wants(A_MASS)) put1(A_MASS, row, floatBitsToUint(pc.sys.mass.v[i]));
    if (wants(A_FLUID)) put1(A_FLUID, row, pc.sys.fluid.v[i]);
    if (wants(A_DENSITY)) put1(A_DENSITY, row, floatBitsToUint(pc.sys.density.v[i]));
    if (wants(A_PRESSURE)) put1(A_PRESSURE, row, floatBitsToUint(pc.sys.pressure.v[i]));
}
