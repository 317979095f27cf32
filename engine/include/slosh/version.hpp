#pragma once
// The engine's version: the CMake project version, and `git describe` of the sources it was
// built from (empty when they were not a git checkout).
#include <string>
#include <string_view>

namespace slosh {

std::string_view version();        // "0.1.0"
std::string_view git_describe();   // "b49575d-dirty", "v0.1.0-3-gb49575d", or ""
std::string version_string();      // "0.1.0 (b49575d-dirty)" or "0.1.0"

}  // namespace slosh
