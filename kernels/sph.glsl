// SPH shared maths: the 2D kernels (constants computed on the host, engine/sph/push.hpp),
// neighbour-cell indexing, the neighbour loop. Include after the push constant block `pc`.
ivec2 cell_of(vec2 x) {
    return clamp(ivec2(floor(x / pc.sys.h)), ivec2(0), pc.sys.cells - 1);
}
uint cell_index(ivec2 c) { return uint(c.x + c.y * pc.sys.cells.x); }

float W_poly6(float r2) {
    float d = pc.sys.h2 - r2;
    return d > 0.0 ? pc.sys.poly6 * d * d * d : 0.0;
}

void check_finite(float value) {
    if (isnan(value) || isinf(value)) {
        atomicMin(pc.status.first_tag, pc.tag);
        atomicAdd(pc.status.count, 1u);
    }
}

// Visits every particle j in the 3x3 cells around x, in the same order on every run (cells
// row by row, indices ascending within a cell):
//     NEIGHBOURS_BEGIN(x, j) ... body using j ... NEIGHBOURS_END
#define NEIGHBOURS_BEGIN(x, j)                                                         \
    {                                                                                  \
        ivec2 c0_ = cell_of(x);                                                        \
        for (int dy_ = -1; dy_ <= 1; ++dy_)                                            \
            for (int dx_ = -1; dx_ <= 1; ++dx_) {                                      \
                ivec2 c_ = c0_ + ivec2(dx_, dy_);                                      \
                if (any(lessThan(c_, ivec2(0))) || any(greaterThanEqual(c_, pc.sys.cells))) \
                    continue;                                                          \
                uint ci_ = cell_index(c_);                                             \
                uint s_ = pc.sys.cell_start.v[ci_], e_ = s_ + pc.sys.cell_count.v[ci_];  \
                for (uint k_ = s_; k_ < e_; ++k_) {                                    \
                    uint j = pc.sys.sorted.v[k_];
#define NEIGHBOURS_END }}}
