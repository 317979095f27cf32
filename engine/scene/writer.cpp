#include "scene/writer.hpp"

#include <cstdio>
#include <cstdlib>

namespace slosh::scene {

json float_value(float v) {
    if (!std::isfinite(v)) return nullptr;   // JSON has no spelling for it (the Reader refuses null)
    if (v == std::floor(v) && std::abs(v) < 9e15f) return static_cast<long long>(v);   // "2", not "2.0"
    char text[32];
    for (int digits = 6; digits <= 9; ++digits) {
        std::snprintf(text, sizeof text, "%.*g", digits, double(v));
        if (std::strtof(text, nullptr) == v) break;
    }
    return std::strtod(text, nullptr);   // dumps as the same short decimal
}

}  // namespace slosh::scene
