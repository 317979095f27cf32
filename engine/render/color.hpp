#pragma once
// Colour space: scene colours are sRGB (what a user picks); kernels blend in linear light
// and gamma-encode what they write (pow(x, 1/2.2), mirrored in kernels/render.glsl).
#include <cmath>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace slosh::render {

inline float linear_from_srgb(float srgb) { return std::pow(srgb, 2.2f); }
inline glm::vec4 linear_rgba(glm::vec3 srgb, float alpha = 1.0f) {
    return {linear_from_srgb(srgb.x), linear_from_srgb(srgb.y), linear_from_srgb(srgb.z), alpha};
}

}  // namespace slosh::render
