#include "interact/format.hpp"

#include <charconv>
#include <cmath>

namespace slosh::interact {

std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == 0.0) return "0";  // also for -0.0: one spelling of zero
    // Whole numbers in full ("1000000000", not "1e+09").
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

}  // namespace slosh::interact
