// Rendering shared by every drawing kernel: the parameters block (mirrored by
// engine/render/params.hpp RenderParams) and the colour space. Colours are linear light;
// images are written gamma-encoded.
layout(buffer_reference, std430, buffer_reference_align = 16) buffer RenderParams {
    vec4 background;
    vec4 obstacle;
    vec4 colors[8];
    float exposure;
};

vec3 decode_gamma(vec3 encoded) { return pow(encoded, vec3(2.2)); }
vec3 encode_gamma(vec3 linear) { return pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)); }

// Style bits of a drawing (engine/render/target.hpp Style), in each drawing kernel's push constants.
const uint STYLE_TRANSPARENT = 1u;      // background alpha 0; what is drawn gives alpha (straight, not premultiplied)
const uint STYLE_NO_OBSTACLES = 2u;     // obstacles are not drawn
const uint STYLE_OBSTACLES_ONLY = 4u;   // only the obstacles are drawn (a separate layer)

// `over` composites in premultiplied linear light: colour c with coverage a over (rgb, alpha).
void over(inout vec3 premultiplied, inout float alpha, vec3 c, float a) {
    premultiplied = c * a + premultiplied * (1.0 - a);
    alpha = a + alpha * (1.0 - a);
}
// Straight-alpha RGBA8 of a premultiplied colour.
uint pack_straight(vec3 premultiplied, float alpha) {
    vec3 rgb = alpha > 0.0 ? premultiplied / alpha : vec3(0.0);
    return packUnorm4x8(vec4(encode_gamma(rgb), alpha));
}
