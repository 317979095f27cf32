// The built-in scene `slosh run` plays without a file: scenes/default.json, embedded in the
// library at build time (engine/CMakeLists.txt), so the file and the built-in scene cannot
// drift apart. It is a small level for the sponge (docs/scenes.md "The default level").
#include <cstdio>
#include <cstdlib>

#include "slosh/scene.hpp"
#include "slosh_scenes/default_scene_json.hpp"

namespace slosh {

SceneConfig default_scene() {
    static const SceneConfig scene = [] {
        Result<SceneConfig> r = parse_scene(kDefaultSceneJson, "the built-in scene (scenes/default.json)");
        if (!r) {   // a build with a broken scenes/default.json; the tests read it first
            std::fprintf(stderr, "slosh: %s\n", r.error().c_str());
            std::abort();
        }
        return *r;
    }();
    return scene;
}

}  // namespace slosh
