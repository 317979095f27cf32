#pragma once
// Overrides ("KEY=VALUE", the CLI's --set) applied to a scene document before it is read.
#include <string>
#include <string_view>

#include "scene/json_reader.hpp"

namespace slosh::scene {

struct Override {
    std::string text;   // as given
    KeyPath path;       // KEY
    json value;         // VALUE
};

// The form: KEY a dotted path of keys ([A-Za-z_][A-Za-z0-9_]*) with [index] suffixes, at most
// 16 segments; VALUE JSON, or a bare word (a string) when it is not JSON and does not start
// like JSON ([, {, ", a digit or -). Throws a SceneError with an empty path naming no source.
Override parse_override(std::string_view text);

// Sets the value at the override's path: keys missing along the way become objects; an
// index must name an existing array element; every step but the last must be an object or
// an array. Throws a SceneError with an empty path on a path the document cannot take.
void apply_override(json& doc, const Override& o);

// "--set KEY=VALUE" for messages (escaped and shortened).
std::string override_label(std::string_view text);

}  // namespace slosh::scene
