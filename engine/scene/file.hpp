#pragma once
// Reading a scene or sweep file whole, within kMaxSceneBytes.
#include <filesystem>
#include <string>
#include <string_view>

#include "slosh/result.hpp"

namespace slosh::scene {

// The file's bytes; ErrorKind::Io when it cannot be read ("<path>: cannot read the file (...);
// allowed: <allowed>"), ErrorKind::BadScene when it is larger than kMaxSceneBytes (refused
// after reading at most one byte past the limit, so /dev/zero is refused too).
Result<std::string> read_file(const std::filesystem::path& path, std::string_view allowed);

}  // namespace slosh::scene
