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

void check_finite(float value) {
    if (isnan(value) || isinf(value)) {
        atomicMin(pc.status.first_tag, pc.tag);
        atomicAdd(pc.status.count, 1u);
    }
}
