#pragma once
// Numbers as text for messages and the CSV: whole numbers below 1e15 in full, others in the
// shortest form that reads back to the same double; '.' as decimal point whatever the locale
// (std::to_chars).
#include <string>

namespace slosh::interact {

std::string format_number(double v);

}  // namespace slosh::interact
