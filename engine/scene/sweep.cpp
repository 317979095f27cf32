// Sweeps: named variants of one scene, each a list of overrides (docs/scenes.md "Sweeps").
#include <set>

#include "scene/file.hpp"
#include "scene/json_reader.hpp"
#include "scene/overrides.hpp"
#include "slosh/scene.hpp"

namespace slosh {

using scene::Reader;
using scene::SceneError;

namespace {

// A variant's name names its output folder: a plain file name on every system.
bool folder_name(const std::string& n) {
    if (n.empty() || n.size() > 64 || n == "." || n == "..") return false;
    for (const char c : n) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                        c == '_' || c == '-';
        if (!ok) return false;
    }
    return true;
}

void variant_schema(const Reader& v, SweepVariant& out, std::set<std::string>& seen) {
    v.keys({"name", "set"});
    const std::string name_rule = "1 to 64 of A-Z a-z 0-9 . _ - (a folder name), not \".\" or \"..\", unique among the variants";
    v.text("name", out.name, name_rule, scene::Need::Required);
    if (!folder_name(out.name)) v.fail("name", scene::clip(scene::escape(out.name, true)) + " is not a folder name", name_rule);
    if (!seen.insert(out.name).second)
        v.fail("name", scene::clip(scene::escape(out.name, true)) + " is already the name of a variant", name_rule);
    const std::string set_rule = "an array of at most " + std::to_string(kMaxOverrides) + " \"KEY=VALUE\" strings";
    v.list("set", out.overrides, std::size_t(kMaxOverrides), set_rule,
           [&](const Reader& item, std::string& text, std::size_t) {
               item.value_text(text, set_rule);
               try {
                   scene::parse_override(text);   // the form now; the scene's rules when applied
               } catch (const SceneError& e) {
                   item.fail("", scene::override_label(text) + ": " + e.what, e.allowed);
               }
           },
           scene::Need::Required);
}

}  // namespace

Result<std::vector<SweepVariant>> parse_sweep(std::string_view text, std::string_view source) {
    using R = Result<std::vector<SweepVariant>>;
    try {
        scene::Document doc = scene::parse_document(text, source);
        if (!doc.error.empty()) return R::failure(ErrorKind::BadScene, doc.error);
        std::vector<SweepVariant> variants;
        std::set<std::string> seen;
        const std::string allowed = "an array of 1 to " + std::to_string(kMaxSweepVariants) + " variant objects";
        try {
            const Reader top(&doc.value);
            top.keys({"variants"});
            top.list("variants", variants, std::size_t(kMaxSweepVariants), allowed,
                     [&](const Reader& v, SweepVariant& out, std::size_t) { variant_schema(v, out, seen); },
                     scene::Need::Required);
            if (variants.empty()) top.fail("variants", "no variants are defined", allowed);
        } catch (const SceneError& e) {
            return R::failure(ErrorKind::BadScene, scene::format_error(source, e));
        }
        return variants;
    } catch (const std::exception& e) {
        return R::failure(ErrorKind::BadScene, scene::format_message(source, e.what(), "a sweep this machine can load"));
    }
}

Result<std::vector<SweepVariant>> load_sweep(const std::filesystem::path& path) {
    Result<std::string> text = scene::read_file(path, "a readable JSON sweep file");
    if (!text) return Result<std::vector<SweepVariant>>(text.failure_info());
    return parse_sweep(*text, path.string());
}

Result<std::vector<SweepRun>> load_sweep_runs(const std::filesystem::path& scene_path,
                                              const std::filesystem::path& sweep_path) {
    using R = Result<std::vector<SweepRun>>;
    auto variants = load_sweep(sweep_path);
    if (!variants) return R(variants.failure_info());
    Result<std::string> text = scene::read_file(scene_path, "a readable JSON scene file");
    if (!text) return R(text.failure_info());
    std::vector<SweepRun> runs;
    for (std::size_t k = 0; k < variants->size(); ++k) {
        const SweepVariant& v = (*variants)[k];
        auto scene = parse_scene(*text, scene_path.string(), v.overrides);
        if (!scene) {
            return R::failure(scene.kind(), scene::clip(scene::show_source(sweep_path.string()) + ": variants[" +
                                                            std::to_string(k) + "] (" + v.name + "): " + scene.error(),
                                                        scene::kMessageChars + 160));
        }
        runs.push_back({v, std::move(*scene)});
    }
    return runs;
}

}  // namespace slosh
