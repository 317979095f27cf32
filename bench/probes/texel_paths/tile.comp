#version 460
// K Jacobi pressure sweeps per dispatch: a 16x16 tile and a halo of K cells loaded into shared
// memory, swept K times (the valid region shrinking by one cell a sweep), the tile written.
layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const int K = 4;
const int T = 16, R = T + 2 * K, RR = R * R;
layout(set = 0, binding = 0, r32f) uniform writeonly imageBuffer p_out;
layout(set = 0, binding = 1, r32f) uniform readonly imageBuffer t_in;
layout(set = 0, binding = 2, r32f) uniform readonly imageBuffer div;
layout(set = 0, binding = 3, r32ui) uniform readonly uimageBuffer flags;
layout(push_constant) uniform P { int W; float h2; uint parity; uint stop; uint check; } pc;
shared float a[RR], b[RR], d[RR];
shared uint fl[RR];
void main() {
    const int S = pc.W + 2;
    const ivec2 origin = ivec2(gl_WorkGroupID.xy) * T + 1 - K;   // grid coords of the region's (0, 0)
    const int lid = int(gl_LocalInvocationIndex);
    for (int q = lid; q < RR; q += T * T) {
        ivec2 g = origin + ivec2(q % R, q / R);
        bool inside = g.x >= 0 && g.y >= 0 && g.x < S && g.y < S;
        int c = g.x + S * g.y;
        fl[q] = inside ? imageLoad(flags, c).r : 1u;
        a[q] = inside ? imageLoad(t_in, c).r : 0.0;
        d[q] = inside ? imageLoad(div, c).r : 0.0;
    }
    barrier();
    for (int k = 1; k <= K; ++k) {
        for (int q = lid; q < RR; q += T * T) {
            int x = q % R, y = q / R;
            if (x < k || y < k || x >= R - k || y >= R - k) continue;
            uint f = fl[q];
            bool odd = (k & 1) == 1;
            float xc = odd ? a[q] : b[q];
            float value = xc;
            if ((f & 1u) == 0u) {
                float w = (f & 2u) != 0u ? xc : (odd ? a[q - 1] : b[q - 1]);
                float e = (f & 4u) != 0u ? xc : (odd ? a[q + 1] : b[q + 1]);
                float so = (f & 8u) != 0u ? xc : (odd ? a[q - R] : b[q - R]);
                float n = (f & 16u) != 0u ? xc : (odd ? a[q + R] : b[q + R]);
                value = ((w + e + so + n) - pc.h2 * d[q]) * 0.25;
            }
            if (odd) b[q] = value; else a[q] = value;
        }
        barrier();
    }
    ivec2 l = ivec2(gl_LocalInvocationID.xy) + K;
    ivec2 g = origin + l;
    if (g.x > pc.W || g.y > pc.W) return;
    int q = l.x + R * l.y;
    if ((fl[q] & 1u) != 0u) return;
    imageStore(p_out, g.x + S * g.y, vec4((K & 1) == 1 ? b[q] : a[q]));
}
