#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Force densities (Müller 2003, 2005): symmetric pressure with the spiky gradient, viscosity
// with the pairwise mean, colour-field surface tension and interface tension; then
// a = f / rho + g.
#include "common.glsl"
#include "sph_types.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool SURFACE = false;     // some fluid has surface tension
layout(constant_id = 3) const bool INTERFACE = false;   // interface tension > 0
layout(constant_id = 4) const bool VISCOSITY = true;    // some fluid has viscosity
layout(push_constant) uniform Push { SPH_HEADER } pc;
#include "sph.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || pc.sys.mass.v[i] <= 0.0) return;
    vec2 xi = pc.sys.pos.v[i], vi = pc.sys.vel.v[i];
    float rho_i = pc.sys.density.v[i], p_i = pc.sys.pressure.v[i];
    Fluid fi = pc.sys.fluids.f[pc.sys.fluid.v[i]];
    float h = pc.sys.h;
    vec2 f_pressure = vec2(0.0), f_visc = vec2(0.0);
    vec2 n = vec2(0.0), nI = vec2(0.0);
    float L = 0.0, LI = 0.0;
    NEIGHBOURS_BEGIN(xi, j)
        vec2 d = xi - pc.sys.pos.v[j];
        float r2 = dot(d, d);
        if (r2 < pc.sys.h2) {
            float r = sqrt(r2);
            float m_j = pc.sys.mass.v[j], rho_j = pc.sys.density.v[j];
            float vol = m_j / rho_j;
            if (j != i) {
                if (r > 0.0) {
                    float hr = h - r;
                    vec2 grad_spiky = pc.sys.grad_spiky * hr * hr * d / r;
                    f_pressure -= m_j * (p_i + pc.sys.pressure.v[j]) / (2.0 * rho_j) * grad_spiky;
                }
                if (VISCOSITY) {
                    float mu = 0.5 * (fi.viscosity + pc.sys.fluids.f[pc.sys.fluid.v[j]].viscosity);
                    f_visc += mu * vol * (pc.sys.vel.v[j] - vi) * pc.sys.lap_visc * (h - r);
                }
            }
            if (SURFACE || INTERFACE) {
                float q = pc.sys.h2 - r2;
                vec2 grad = pc.sys.grad_poly6 * q * q * d;
                float lap = pc.sys.lap_poly6 * q * (pc.sys.h2 - 3.0 * r2);
                if (SURFACE) { n += vol * grad; L += vol * lap; }
                if (INTERFACE) {
                    float c = pc.sys.fluids.f[pc.sys.fluid.v[j]].interface_color;
                    nI += vol * c * grad;
                    LI += vol * c * lap;
                }
            }
        }
    NEIGHBOURS_END
    vec2 f = f_pressure + f_visc;
    if (SURFACE && fi.surface_tension > 0.0 && length(n) > pc.sys.normal_threshold)
        f -= fi.surface_tension * L * normalize(n);
    if (INTERFACE && length(nI) > pc.sys.normal_threshold)
        f -= pc.sys.interface_tension * LI * normalize(nI);
    vec2 a = f / rho_i + pc.sys.gravity;
    pc.sys.acc.v[i] = a;
    check_finite(a.x + a.y);
}
