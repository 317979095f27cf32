#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Density rho_i = sum_j m_j W_poly6 (j includes i) and pressure from the equation of state.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const uint EOS = 1u;     // 0 linear, 1 clamped, 2 Tait
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i];
    float rho = 0.0;
    NEIGHBOURS_BEGIN(xi, j)
        vec2 d = xi - pc.sys.pos.v[j];
        rho += pc.sys.mass.v[j] * W_poly6(dot(d, d));
    NEIGHBOURS_END
    Fluid f = pc.sys.fluids.f[pc.sys.fluid.v[i]];
    float p;
    if (EOS == 2u) p = f.stiffness * f.rest_density / 7.0 * (pow(rho / f.rest_density, 7.0) - 1.0);
    else p = f.stiffness * (rho - f.rest_density);
    if (EOS == 1u) p = max(p, 0.0);
    pc.sys.density.v[i] = rho;
    pc.sys.pressure.v[i] = p;
    check_finite(rho + p);
}
