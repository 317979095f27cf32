#include "slosh/version.hpp"

#include "slosh_git.h"

namespace slosh {

std::string_view version() { return SLOSH_VERSION; }
std::string_view git_describe() { return SLOSH_GIT_DESCRIBE; }
std::string version_string() {
    std::string s(version());
    if (!git_describe().empty()) s += " (" + std::string(git_describe()) + ")";
    return s;
}

}  // namespace slosh
