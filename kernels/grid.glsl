// Grid indexing and the boundary rule (docs/kernels.md, "Layout", "Boundary rule").
// Include after the push constant block `pc`, which starts with GRID_HEADER.

const uint KIND_SCALAR = 0u;
const uint KIND_U = 1u;
const uint KIND_V = 2u;

int stride() { return pc.W + 2; }
int cells() { return (pc.W + 2) * (pc.H + 2); }
int idx(ivec2 ij) { return ij.x + stride() * ij.y; }
bool is_solid(int cell) { return pc.solid.v[cell] != 0u; }

// The interior cell this invocation owns, or false for the tail of the dispatch.
bool interior_cell(out ivec2 ij) {
    ij = ivec2(gl_GlobalInvocationID.xy) + ivec2(1);
    return ij.x <= pc.W && ij.y <= pc.H;
}

// The cell a solver sweep's invocation owns. parity 2 (Jacobi): interior_cell, the dispatch
// covers W x H. parity 0 or 1 (a red-black half-sweep): only that colour is launched, the
// dispatch covers ceil(W/2) x H and invocation (x, y) owns cell (2x + 1 + o, y + 1) with the
// row offset o = (y + 2 + parity) & 1, so that (i + j) & 1 == parity.
bool sweep_cell(uint parity, out ivec2 ij) {
    if (parity >= 2u) return interior_cell(ij);
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ij = ivec2(2 * g.x + 1 + ((g.y + 2 + int(parity)) & 1), g.y + 1);
    return ij.x <= pc.W && ij.y <= pc.H;
}

// Neighbour `n` of fluid cell `c` as a stencil sees it: its value, or the ghost value
// for a solid neighbour (scalars: Neumann; u, v: normal component reflected).
float tap(Floats x, int base, int n, float xc, uint kind, bool x_axis) {
    if (!is_solid(n)) return x.v[base + n];
    bool normal = (kind == KIND_U && x_axis) || (kind == KIND_V && !x_axis);
    return normal ? -xc : xc;
}

float neighbour_sum(Floats x, int base, int c, uint kind) {
    float xc = x.v[base + c];
    return tap(x, base, c - 1, xc, kind, true) + tap(x, base, c + 1, xc, kind, true) +
           tap(x, base, c - stride(), xc, kind, false) + tap(x, base, c + stride(), xc, kind, false);
}

#ifdef GRID_TEXELS
// The solver sweeps' (diffuse, pressure) neighbour sum of the storage texel buffer `t_in` the
// including kernel declares, from the cell's flags word, precomputed on the host
// (GridFluid::solver_flags_): bit 0 the cell is solid, bits 1-4 its W, E, S, N neighbour is.
// Same taps, same order as neighbour_sum, but one load for the five solid tests and every tap
// loaded unconditionally (a solid cell holds 0) and selected: no divergence.
float texel_neighbour_sum(int base, int c, uint kind, uint f) {
    float xc = imageLoad(t_in, base + c).r;
    float gx = kind == KIND_U ? -xc : xc, gy = kind == KIND_V ? -xc : xc;
    float w = (f & 2u) != 0u ? gx : imageLoad(t_in, base + c - 1).r;
    float e = (f & 4u) != 0u ? gx : imageLoad(t_in, base + c + 1).r;
    float s = (f & 8u) != 0u ? gy : imageLoad(t_in, base + c - stride()).r;
    float n = (f & 16u) != 0u ? gy : imageLoad(t_in, base + c + stride()).r;
    return w + e + s + n;
}
#endif

void check_finite(float value) {
    if (isnan(value) || isinf(value)) {
        atomicMin(pc.status.first_tag, pc.tag);
        atomicAdd(pc.status.count, 1u);
    }
}
