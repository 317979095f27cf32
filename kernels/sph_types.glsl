// SPH types (docs/kernels.md, "Particle fluid"): the particle buffers and the system block,
// mirrored by engine/sph/push.hpp. Include before the push constant block, which starts with
// SPH_HEADER; include sph.glsl after it.

layout(buffer_reference, std430, buffer_reference_align = 8) buffer Vec2s { vec2 v[]; };

// The format of a vec2 column read as a texel buffer, and its load and store: with SPH_RG
// (the kernels' `_rg` variants, kernels/CMakeLists.txt) one rg32f texel an element, one load;
// else two r32f texels an element.
#ifdef SPH_RG
#define VEC2_TEXELS rg32f
#define TEXEL_VEC2(image, e) imageLoad(image, int(e)).rg
#define STORE_VEC2(image, e, value) imageStore(image, int(e), vec4((value), 0.0, 0.0))
#else
#define VEC2_TEXELS r32f
#define TEXEL_VEC2(image, e) vec2(imageLoad(image, int(2u * (e))).r, imageLoad(image, int(2u * (e) + 1u)).r)
#define STORE_VEC2(image, e, value)                              \
    {                                                            \
        vec2 v_ = (value);                                       \
        imageStore(image, int(2u * (e)), vec4(v_.x));            \
        imageStore(image, int(2u * (e) + 1u), vec4(v_.y));       \
    }
#endif

struct Fluid {
    float rest_density, stiffness, viscosity, surface_tension;
    float interface_color;
    float cohesion;    // dfsph, wcsph: gamma C_norm / h^2 (sph_solver.glsl "surface tension")
    float curvature;   // dfsph, wcsph: gamma / h^2
    float pad2;
    vec4 color;   // linear RGB
};
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Fluids { Fluid f[]; };

#include "geometry.glsl"
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Boxes { vec4 b[]; };

// Everything about the particle system that does not change per dispatch (engine/sph/push.hpp).
layout(buffer_reference, std430, buffer_reference_align = 16) buffer SphSystem {
    Vec2s pos; Vec2s vel; Vec2s acc;
    Floats mass; Uints fluid; Floats density; Floats pressure;
    Uints cell; Uints sorted; Uints cell_start; Uints cell_count; Uints block_sums; Uints cursor;
    Uints id;        // per slot: the particle's stable id (0xffffffff: free slot)
    Uints slot_of;   // per id index (id & 0xffffff): the slot that holds it
    Fluids fluids; Solids solids; Boxes kill;
    vec2 domain; vec2 gravity;
    float h, h2, poly6, grad_poly6;     // support, h^2, 4/(pi h^8), -24/(pi h^8)
    float lap_poly6, grad_spiky, lap_visc, skin;   // -48/(pi h^8), -30/(pi h^5), 40/(pi h^5), 0.1 h
    ivec2 cells; uint n_solids; uint n_kill;
    float interface_tension, restitution, friction, normal_threshold;
    // --- dfsph, pbf, wcsph (docs/kernels.md "Particle fluid: the incompressible solvers") ---
    // Each column exists only for the solvers named beside it (engine/sph/particle_fluid.cpp
    // SlotState); elsewhere its address is 0 and no pass built for that solver touches it.
    Floats volume;    // rest volume V0 = m / rho0 of the particle's fluid
    Floats theta;     // rest-volume density sum_j V0_j W_ij + sum_b V_b W_ib (= rho / rho0)
    Floats kappa;     // dfsph: density-solve kappa (warm start); pbf: sum of lambda; wcsph: p / theta^2
    Floats kappa_v;   // dfsph: divergence-solve kappa (warm start)
    Floats factor;    // dfsph: the diagonal D_i; pbf: lambda_i
    Floats dkappa;    // dfsph: this iteration's change of kappa
    Vec2s aux;        // scratch vec2 (XSPH output, pbf's ping-pong positions)
    Vec2s pred;       // pbf: the positions at the start of the substep; dfsph, wcsph with surface
                      // tension: the normal n_i = h sum_j V0_j gradW_ij (sph_solver.glsl)
    Vec2s dv_wall;    // velocity change from boundary particles this substep (friction)
    Floats sink;      // energy of particles removed by kill zones this step (monitor)
    Floats work;      // work done on the particle by moving obstacles this step (monitor)
    Uints nbr;        // per particle, max_nbr entries: fluid neighbours, then boundary particles
    Uints nbr_count;  // fluid count | total count << 16
    Vec2s nbr_grad;   // dfsph: grad W_ij per list entry (positions are fixed during its solves)
    Vec2s bpos; Floats bvol; Vec2s bvel;                 // boundary particles
    Uints bcell_start; Uints bcell_count; Uints bsorted; // and their neighbour grid
    Uints bcell; Uints bcursor;
    Uints rank; Uints live_slot;                         // reorder by cell (reorder_every > 0)
    Uints monitor;    // the energy monitor's persistent words (sph_check_energy.comp); every solver
    Floats partials;  // its per-workgroup partial sums
    float W_c, G_c, spacing, V0_lat;          // kernel sigma (2D), sigma / h, lattice spacing and volume
    float wall_factor, c0, alpha, xsph;       // boundary pressure factor, wcsph sound speed and AV, XSPH c
    float eps_pbf, omega, phi0, eta2;         // pbf relaxation, dfsph Jacobi weight, potential offset, 0.01 h^2
    uint kernel_type; uint max_nbr; uint n_boundary; uint capacity;
    float mu_f, theta_free, h_domain, d_floor;  // Coulomb coefficient, dfsph free-surface theta, domain height along g, smallest D
};

// One frame's statistics (engine/sph/push.hpp SphStatsHeader), in the frame's status region.
layout(buffer_reference, std430, buffer_reference_align = 4) buffer SphStats {
    uint max_speed;   // float bits of max |v| (non-negative floats order as uints)
    uint max_accel;   // float bits of max |a|
    uint killed;      // slots freed by kill zones and removals (slot and id pairs follow)
    uint max_height;  // float bits of the highest particle's height along -g above the lowest corner
    uint max_depth;   // float bits of the largest (domain height - particle height): the lowest one
    uint pad0, pad1, pad2;
    uint killed_index[];   // 2 per kill: the slot, the particle's id
};

const uint NO_PARTICLE = 0xffffffffu;
const uint ID_INDEX_MASK = 0x00ffffffu;

#define SPH_HEADER Status status; SphSystem sys; SphStats stats; uint count; uint tag; float dt; uint extra;

