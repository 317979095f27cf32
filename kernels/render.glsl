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
