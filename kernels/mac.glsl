// The staggered (MAC) velocity layout (docs/kernels.md "MAC layout"). Include after grid.glsl.
// Plane 0 of a velocity field holds u on the vertical faces: u(i, j) at stored index idx(i, j)
// is the east face of cell (i, j), at world (i h, (j - 1/2) h); plane 1 holds v on the
// horizontal faces: v(i, j) is the north face of cell (i, j), at ((i - 1/2) h, j h). In grid
// coordinates (cell (i, j)'s centre at (i, j)) u(i, j) sits at (i + 1/2, j), v(i, j) at (i, j + 1/2).
// A face is solid when either cell it separates is (the ring counts): its normal velocity is 0,
// and every kernel keeps 0 stored there.

// Face `c` (storage index) of plane `axis` (0: u, 1: v) is solid.
bool face_solid(int c, int axis) { return is_solid(c) || is_solid(axis == 0 ? c + 1 : c + stride()); }
// Inside the solids: both cells solid (interpolation drops these taps; the faces on a solid's
// boundary, one side fluid, hold their 0 and are kept).
bool face_inside(int c, int axis) { return is_solid(c) && is_solid(axis == 0 ? c + 1 : c + stride()); }
