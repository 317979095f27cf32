#pragma once
// Reading an input timeline out of a JSON value already parsed (for a scene's "player.inputs"
// key as well as a separate replay file). Throws InputError on the first bad value.
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "slosh/player.hpp"

namespace slosh::interact {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// `keys` is the array; `path` its key path ("inputs", "player.inputs"); `source` the file.
InputTimeline read_input_keys(const nlohmann::json& keys, const std::string& path, std::string_view source);

}  // namespace slosh::interact
