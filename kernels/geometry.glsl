// Scene geometry as the particle kernels see it: solids (boxes and circles) as signed
// distance functions, d > 0 outside the solid (docs/kernels.md "integrate"). Mirrored on the
// host by engine/geometry/distance.hpp, used by every kernel that needs a solid's distance.

struct Solid {
    vec4 shape;      // box: min.xy, max.xy; circle: centre.xy, radius, 0
    uint kind;       // 0 box, 1 circle
    uint pad0;
    vec2 velocity;   // of a moving (kinematic) solid, m/s; 0 for a still one
};
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Solids { Solid s[]; };

// Signed distance and its unit gradient. Inside a box the gradient points to the nearest
// face; at a tie (equally near two faces) the vertical face wins (q.x > q.y strictly for x).
float solid_distance(Solid s, vec2 x, out vec2 grad) {
    if (s.kind == 1u) {
        vec2 d = x - s.shape.xy;
        float len = length(d);
        grad = len > 0.0 ? d / len : vec2(0.0, 1.0);
        return len - s.shape.z;
    }
    vec2 c = 0.5 * (s.shape.xy + s.shape.zw), e = 0.5 * (s.shape.zw - s.shape.xy);
    vec2 q = abs(x - c) - e;
    vec2 sgn = vec2(x.x < c.x ? -1.0 : 1.0, x.y < c.y ? -1.0 : 1.0);
    if (q.x > 0.0 || q.y > 0.0) {
        vec2 o = max(q, vec2(0.0));
        float len = length(o);
        grad = sgn * o / len;
        return len;
    }
    grad = q.x > q.y ? vec2(sgn.x, 0.0) : vec2(0.0, sgn.y);
    return max(q.x, q.y);
}

float solid_distance(Solid s, vec2 x) {
    vec2 unused;
    return solid_distance(s, x, unused);
}
