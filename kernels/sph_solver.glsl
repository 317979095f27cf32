// Shared by the incompressible solvers (dfsph, pbf, wcsph; docs/kernels.md "Particle fluid:
// the incompressible solvers"): the cubic spline and Wendland C2 kernels in 2D, the neighbour
// list loops, the solid clamp, Coulomb friction, kill zones, statistics and the energy terms
// of the monitor. Include after sph.glsl.

// --- kernels (2D: the integral of W over the disc of radius h is 1) -------------------------
// Cubic spline (Monaghan 1992): W = sigma (6 (q^3 - q^2) + 1) for q <= 1/2, sigma 2 (1 - q)^3
// for q <= 1, sigma = 40 / (7 pi h^2). Wendland C2: W = 7/(pi h^2) (1 - q)^4 (1 + 4q).
// The constants as one value a pair loop loads once (kernel_constants() before the loop): read
// from pc.sys inside the loop, each is a load by address per pair, which llvmpipe runs lane by
// lane (docs/architecture.md "Kernels on llvmpipe"). Same values, same arithmetic.
struct SphKernel {
    float h, W_c, G_c;
    uint type;   // 1: Wendland C2, else the cubic spline
};
SphKernel kernel_constants() { return SphKernel(pc.sys.h, pc.sys.W_c, pc.sys.G_c, pc.sys.kernel_type); }

float W_k(float r, SphKernel c) {
    float q = r / c.h;
    if (q >= 1.0) return 0.0;
    if (c.type == 1u) {
        float a = 1.0 - q, a2 = a * a;
        return c.W_c * a2 * a2 * (1.0 + 4.0 * q);
    }
    if (q <= 0.5) return c.W_c * (6.0 * q * q * (q - 1.0) + 1.0);
    float a = 1.0 - q;
    return c.W_c * 2.0 * a * a * a;
}
float W_k(float r) { return W_k(r, kernel_constants()); }

// dW/dr (<= 0).
float dW_k(float r, SphKernel c) {
    float q = r / c.h;
    if (q >= 1.0) return 0.0;
    if (c.type == 1u) {
        float a = 1.0 - q;
        return -c.G_c * 20.0 * q * a * a * a;
    }
    if (q <= 0.5) return c.G_c * 6.0 * q * (3.0 * q - 2.0);
    float a = 1.0 - q;
    return -c.G_c * 6.0 * a * a;
}
float dW_k(float r) { return dW_k(r, kernel_constants()); }

// grad_i W(x_i - x_j) for d = x_i - x_j: dW/dr d / r (0 at r = 0).
vec2 grad_k(vec2 d, SphKernel c) {
    float r = length(d);
    return r > 0.0 ? (dW_k(r, c) / r) * d : vec2(0.0);
}
vec2 grad_k(vec2 d) { return grad_k(d, kernel_constants()); }

float rest_density(uint i) { return pc.sys.fluids.f[pc.sys.fluid.v[i]].rest_density; }

// --- surface tension (Akinci, Akinci & Teschner 2013; docs/kernels.md "Surface tension in
// wcsph and dfsph") ----------------------------------------------------------------------------
// The normal n_i = h sum_j V0_j gradW_ij over the fluid neighbours (pointing into the fluid,
// 0 inside it), computed in the density pass into pred; per fluid pair the cohesion and the
// curvature term, both antisymmetric, scaled by K_ij = 2 / (theta_i + theta_j):
//   a_i += -K_ij m_j [ g^c_ij c(r / h) x_ij / r + g^k_ij (n_i - n_j) ]
// with g^c = gamma C_norm / h^2 (the 2D-normalised cohesion kernel's factor) and g^k =
// gamma / h^2 per fluid (engine/sph/kernels.hpp surface_gamma), the pair's mean of the two.
float cohesion_shape(float q) {
    if (q <= 0.0 || q > 1.0) return 0.0;
    float a = (1.0 - q) * q, a3 = a * a * a;
    return q > 0.5 ? a3 : 2.0 * a3 - 1.0 / 64.0;
}
vec2 surface_pair(uint i, uint j, vec2 d, float r, vec2 ni, float theta_i) {
    Fluid fi = pc.sys.fluids.f[pc.sys.fluid.v[i]], fj = pc.sys.fluids.f[pc.sys.fluid.v[j]];
    float K = 2.0 / (theta_i + pc.sys.theta.v[j]);
    float gc = 0.5 * (fi.cohesion + fj.cohesion), gk = 0.5 * (fi.curvature + fj.curvature);
    return (-K * pc.sys.mass.v[j]) * ((gc * cohesion_shape(r / pc.sys.h) / r) * d + gk * (ni - pc.sys.pred.v[j]));
}

// --- neighbour lists (sph_find_neighbours.comp): fluid entries first, then boundary ----------
//     FLUID_BEGIN(i, j, k) ... j: the neighbour's slot, k: its list entry ... FLUID_END
//     BOUNDARY_BEGIN(i, b, k) ... b: the boundary particle ... BOUNDARY_END
#define FLUID_BEGIN(i, j, k)                                                           \
    {                                                                                  \
        uint nf_ = pc.sys.nbr_count.v[i] & 0xffffu;                                    \
        uint base_ = (i) * pc.sys.max_nbr;                                             \
        for (uint k = base_; k < base_ + nf_; ++k) {                                   \
            uint j = pc.sys.nbr.v[k];
#define FLUID_END }}
// The fluid loop of a kernel that reads its per-pair columns as storage texel buffers (pushed
// descriptors; docs/architecture.md "Kernels on llvmpipe": llvmpipe loads a texel without the
// per-lane loop of a load through an address). Define SPH_TEXELS before including this file;
// binding 0 is then the neighbour lists, the kernel declares the rest from binding 1 on. A vec2
// column is read through its VEC2_TEXELS view (sph_types.glsl): TEXEL_VEC2, STORE_VEC2.
#ifdef SPH_TEXELS
layout(set = 0, binding = 0, r32ui) uniform readonly uimageBuffer t_nbr;
#define FLUID_TEXELS_BEGIN(i, j, k)                                                    \
    {                                                                                  \
        uint nf_ = pc.sys.nbr_count.v[i] & 0xffffu;                                    \
        uint base_ = (i) * pc.sys.max_nbr;                                             \
        for (uint k = base_; k < base_ + nf_; ++k) {                                   \
            uint j = imageLoad(t_nbr, int(k)).r;
#define BOUNDARY_TEXELS_BEGIN(i, b, k)                                                 \
    {                                                                                  \
        uint c_ = pc.sys.nbr_count.v[i];                                               \
        uint base_ = (i) * pc.sys.max_nbr;                                             \
        for (uint k = base_ + (c_ & 0xffffu); k < base_ + (c_ >> 16); ++k) {           \
            uint b = imageLoad(t_nbr, int(k)).r;
#endif
#define BOUNDARY_BEGIN(i, b, k)                                                        \
    {                                                                                  \
        uint c_ = pc.sys.nbr_count.v[i];                                               \
        uint base_ = (i) * pc.sys.max_nbr;                                             \
        for (uint k = base_ + (c_ & 0xffffu); k < base_ + (c_ >> 16); ++k) {           \
            uint b = pc.sys.nbr.v[k];
#define BOUNDARY_END }}

// --- energy (the monitor, sph_check_energy.comp) ---------------------------------------------
// Potential per unit mass, phi(x) = -g.x + phi0 >= 0 everywhere in the domain (phi0 puts its
// zero at the domain's lowest corner).
float potential(vec2 x) { return -dot(pc.sys.gravity, x) + pc.sys.phi0; }
float energy_of(float m, vec2 x, vec2 v) { return m * (0.5 * dot(v, v) + potential(x)); }

// --- solids ----------------------------------------------------------------------------------
// The last resort behind the boundary particles: a particle found within the skin of a solid
// or outside the domain is put back onto the skin, and its velocity relative to the solid
// loses its approaching normal part. What that does to the particle's energy against a moving
// solid is the solid's work (monitor).
void clamp_to_fluid(uint i, inout vec2 x, inout vec2 v, bool with_velocity) {
    float b = pc.sys.skin;
    float m = pc.sys.mass.v[i];
    for (uint k = 0u; k < pc.sys.n_solids; ++k) {
        vec2 n;
        Solid s = pc.sys.solids.s[k];
        float dist = solid_distance(s, x, n);
        if (dist < b) {
            x += (b - dist) * n;
            if (with_velocity) {
                vec2 u = v - s.velocity;
                float un = dot(u, n);
                if (un < 0.0) {
                    vec2 dv = -un * n;
                    pc.sys.work.v[i] += m * dot(dv, s.velocity);
                    v += dv;
                }
            }
        }
    }
    vec2 lo = vec2(b), hi = pc.sys.domain - b;
    if (with_velocity) {
        if (x.x < lo.x) v.x = max(v.x, 0.0);
        if (x.x > hi.x) v.x = min(v.x, 0.0);
        if (x.y < lo.y) v.y = max(v.y, 0.0);
        if (x.y > hi.y) v.y = min(v.y, 0.0);
    }
    x = clamp(x, lo, hi);
}

// Coulomb friction once per substep: dv_wall is the velocity change the boundary particles'
// pressure gave particle i this substep (its normal impulse per mass), u the velocity
// relative to the boundary there. The tangential part of u loses at most mu_f |dv_wall|.
vec2 coulomb(vec2 v, vec2 dvw, vec2 wall_velocity) {
    float dn = length(dvw);
    if (pc.sys.mu_f <= 0.0 || dn <= 0.0) return v;
    vec2 n = dvw / dn;
    vec2 u = v - wall_velocity;
    vec2 ut = u - dot(u, n) * n;
    float lt = length(ut);
    if (lt <= 0.0) return v;
    return v - ut * (min(lt, pc.sys.mu_f * dn) / lt);
}

// The W-weighted velocity of the boundary particles around particle i (0 for still walls).
vec2 boundary_velocity(uint i, vec2 xi) {
    vec2 sum = vec2(0.0);
    float w = 0.0;
    BOUNDARY_BEGIN(i, b, k)
        float wb = pc.sys.bvol.v[b] * W_k(length(xi - pc.sys.bpos.v[b]));
        sum += wb * pc.sys.bvel.v[b];
        w += wb;
    BOUNDARY_END
    return w > 0.0 ? sum / w : vec2(0.0);
}

// --- end of a substep: kill zones, statistics, the CFL flag ----------------------------------
// A particle that moved more than h in one substep has outrun the neighbours it should have
// felt: flagged (counted in the first pass that flags any, so the count is of particles).
void finish_particle(uint i, vec2 x, vec2 v, vec2 a, float moved) {
    if (moved > pc.sys.h) {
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
        vec4 box = pc.sys.kill.b[k];
        if (all(greaterThanEqual(x, box.xy)) && all(lessThanEqual(x, box.zw))) {
            pc.sys.sink.v[i] += energy_of(pc.sys.mass.v[i], x, v);
            pc.sys.mass.v[i] = 0.0;
            uint id = pc.sys.id.v[i];
            pc.sys.id.v[i] = NO_PARTICLE;
            uint slot = atomicAdd(pc.stats.killed, 1u);
            if (slot < pc.sys.capacity) {
                pc.stats.killed_index[2u * slot] = i;
                pc.stats.killed_index[2u * slot + 1u] = id;
            }
            break;
        }
    }
}
