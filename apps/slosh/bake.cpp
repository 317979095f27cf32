// slosh bake: a flipbook atlas of a scene for a game engine, with a JSON sidecar (layout, fps,
// frame range, loop, the scene) and optionally a motion-vector atlas for frame blending.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "slosh/bake.hpp"
#include "slosh/output.hpp"
#include "slosh/version.hpp"

namespace fs = std::filesystem;

namespace slosh::cli {

namespace {

Result<bool> check_new_file(const fs::path& path, bool overwrite) {
    std::error_code ec;
    if (fs::exists(path, ec) && !overwrite)
        return Result<bool>::failure(ErrorKind::Io, path.string() + ": exists; allowed: a new file, or pass --overwrite to replace it");
    if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
        return Result<bool>::failure(ErrorKind::Io, path.string() + ": exists and is not a file; allowed: a file name");
    return true;
}

}  // namespace

int bake(const BakeOptions& o) {
    // Every argument is checked before the simulation starts.
    std::smatch m;
    const std::regex grid_pattern(R"((\d{1,3})x(\d{1,3}))");
    if (!std::regex_match(o.atlas, m, grid_pattern) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
        return fail("--atlas: '" + o.atlas + "' is not a layout; allowed: CxR columns by rows, each in [1, 999], e.g. 8x8");
    const int columns = std::stoi(m[1]), rows = std::stoi(m[2]), tiles = columns * rows;
    if (o.loop < 0 || o.loop >= tiles)
        return fail("--loop: " + std::to_string(o.loop) + " is out of range; allowed: 0 (no loop) to " +
                    std::to_string(tiles - 1) + " tiles cross-faded into the start (fewer than the atlas holds)");
    const fs::path out = o.out;
    if (out.extension() != ".png") return fail("--out: '" + o.out + "' does not end in .png; allowed: an atlas file name, e.g. fx.png");
    const fs::path sidecar = fs::path(out).replace_extension(".json");
    const fs::path motion_path = out.parent_path() / (out.stem().string() + "_motion.png");
    for (const fs::path& p : o.motion ? std::vector<fs::path>{out, sidecar, motion_path} : std::vector<fs::path>{out, sidecar})
        if (auto r = check_new_file(p, o.overwrite); !r) return fail(r.error());
    const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (auto r = check_output_dir(folder, true); !r) return fail(r.error());

    Result<SceneConfig> scene = load(o.scene, o.overrides);
    if (!scene) return fail(scene.error());
    if (o.motion && o.motion_source == "grid" && !scene->grid)
        return fail("--motion-source: grid, but the scene has no grid; allowed: particles or auto");
    if (o.motion && o.motion_source == "particles" && !scene->particles)
        return fail("--motion-source: particles, but the scene has no particles; allowed: grid or auto");
    SimulationOptions so;
    so.device = o.device;
    so.validation = validation_from_env();
    so.transparent = o.transparent;
    so.obstacles = o.no_obstacles ? ObstacleDrawing::Omit : ObstacleDrawing::Draw;
    if (!o.tile.empty()) {
        auto size = parse_size("--tile", o.tile);
        if (!size) return fail(size.error());
        so.render_width = size->first;
        so.render_height = size->second;
    }
    const int tile_w = so.render_width > 0 ? so.render_width : scene->render.width;
    const int tile_h = so.render_height > 0 ? so.render_height : scene->render.height;
    if (std::int64_t(tile_w) * columns > 16384 || std::int64_t(tile_h) * rows > 16384)
        return fail("--atlas: " + o.atlas + " tiles of " + std::to_string(tile_w) + "x" + std::to_string(tile_h) +
                    " make a " + std::to_string(tile_w * columns) + "x" + std::to_string(tile_h * rows) +
                    " atlas; allowed: at most 16384 pixels a side (set a smaller --tile)");
    // Tile k shows frame start + k·every; a loop renders `loop` more after the last.
    const int rendered = tiles + o.loop;
    const std::int64_t simulated = o.start + std::int64_t(rendered - 1) * o.every + 1;
    if (auto r = check_run_length("--start, --every, --atlas and --loop", simulated, *scene); !r) return fail(r.error());
    const int last = int(simulated - 1);
    auto sim = Simulation::create(*scene, so);
    if (!sim) return fail(sim.error());
    Simulation& s = **sim;

    const bool want_grid_motion = o.motion && scene->grid && o.motion_source != "particles";
    const bool want_particle_motion = o.motion && scene->particles && o.motion_source != "grid";
    const double seconds = double(o.every) * scene->time.steps_per_frame * scene->time.dt;
    glm::vec2 domain{0.0f};
    if (scene->particles) domain = scene->particles->domain;
    std::fprintf(stderr, "slosh: baking %s on %s: %dx%d tiles of %dx%d from frame %d every %d (%d frames)%s\n",
                 scene->name.c_str(), s.device().name.c_str(), columns, rows, tile_w, tile_h, o.start, o.every, last + 1,
                 o.loop ? (", loop over " + std::to_string(o.loop) + " tiles").c_str() : "");
    std::vector<Image> frames;
    std::vector<MotionField> motions;
    Progress progress(last + 1);
    for (int f = 0; f <= last; ++f) {
        const bool tile = f >= o.start && (f - o.start) % o.every == 0;
        if (!s.advance(tile)) break;
        if (tile && o.motion) {
            const GridSnapshot g = want_grid_motion ? s.snapshot() : GridSnapshot{};
            MotionField mg = want_grid_motion ? grid_motion(g, scene->grid->h(), tile_w, tile_h, seconds)
                                              : MotionField{tile_w, tile_h, std::vector<glm::vec2>(std::size_t(tile_w) * std::size_t(tile_h))};
            if (want_particle_motion) {
                std::vector<float> coverage;
                const MotionField mp = particle_motion(s.particle_snapshot(), scene->particles->h, domain, tile_w,
                                                       tile_h, seconds, &coverage);
                mg = combine_motion(mp, coverage, mg);
            }
            motions.push_back(std::move(mg));
        }
        while (auto img = s.take_image(false)) frames.push_back(std::move(*img));
        progress.update(f + 1);
    }
    while (auto img = s.take_image(true)) frames.push_back(std::move(*img));
    if (s.blowup()) return fail(s.blowup()->message());
    if (int(frames.size()) != rendered)
        return fail("bake: " + std::to_string(frames.size()) + " frames came back of " + std::to_string(rendered));

    std::vector<Image> tile_images = o.loop ? loop_frames(frames, o.loop) : frames;
    auto atlas = make_atlas(tile_images, columns, rows);
    if (!atlas) return fail(atlas.error());
    if (auto r = write_png(out, *atlas); !r) return fail(r.error());
    float scale = o.motion_scale, largest = 0;
    if (o.motion) {
        std::vector<MotionField> tile_motion;
        for (int i = 0; i < tiles; ++i)
            tile_motion.push_back(i < o.loop ? blend_motion(motions[std::size_t(tiles + i)], motions[std::size_t(i)],
                                                            loop_weight(i, o.loop))
                                             : motions[std::size_t(i)]);
        for (const MotionField& mf : tile_motion) largest = std::max(largest, max_displacement(mf));
        if (scale <= 0) scale = largest > 0 ? 0.5f / largest : 1.0f;   // the full range, no clipping
        std::vector<Image> encoded;
        for (const MotionField& mf : tile_motion) encoded.push_back(encode_motion(mf, scale));
        auto motion_atlas = make_atlas(encoded, columns, rows);
        if (!motion_atlas) return fail(motion_atlas.error());
        if (auto r = write_png(motion_path, *motion_atlas); !r) return fail(r.error());
    }

    // The sidecar: everything an engine needs to play the atlas, and how it was made.
    nlohmann::json j;
    j["atlas"] = out.filename().string();
    j["layout"] = {{"columns", columns},
                   {"rows", rows},
                   {"tiles", tiles},
                   {"tile_size", {tile_w, tile_h}},
                   {"size", {atlas->width, atlas->height}},
                   {"order", "row-major from the top left: tile k at column k % columns, row k / columns"}};
    j["fps"] = 1.0 / seconds;
    j["seconds_per_tile"] = seconds;
    j["frames"] = {{"first", o.start}, {"every", o.every}, {"last_tile", o.start + (tiles - 1) * o.every},
                   {"simulated", last + 1}};
    j["loop"] = o.loop ? nlohmann::json{{"overlap", o.loop},
                                        {"rule", "tile i < overlap is (1 - w) frame(first + (tiles + i) every) + w frame(first + "
                                                 "i every), w = (i + 1) / (overlap + 1), blended with premultiplied alpha in "
                                                 "linear light; the last tile is followed by frames that fade from the end "
                                                 "into the start"}}
                       : nlohmann::json(nullptr);
    j["alpha"] = o.transparent ? "straight (not premultiplied); 0 where there is no fluid" : "opaque";
    j["obstacles"] = o.no_obstacles ? "omitted" : "drawn";
    j["color_space"] = "gamma 2.2 encoded (sRGB-like)";
    if (o.motion) {
        j["motion"] = {{"atlas", motion_path.filename().string()},
                       {"source", want_grid_motion && want_particle_motion ? "particles over grid"
                                  : want_grid_motion                        ? "grid"
                                                                            : "particles"},
                       {"encoding", "R = 0.5 + scale * du, G = 0.5 + scale * dv, B = 0, A = 1, 8-bit linear (no gamma); "
                                    "(du, dv) is the displacement over one tile interval in tile UV (u right, v down; use "
                                    "1 - G for v up)"},
                       {"scale", scale},
                       {"max_displacement", largest}};
    }
    j["scene"] = {{"name", scene->name},
                  {"source", source_name(o.scene)},
                  {"overrides", o.overrides},
                  {"definition", nlohmann::json::parse(to_json(*scene), nullptr, false)}};
    j["slosh"] = {{"version", std::string(version())}, {"git", std::string(git_describe())}};
    j["device"] = s.device().name;
    {
        const fs::path tmp = fs::path(sidecar.string() + ".tmp");
        std::ofstream f(tmp, std::ios::binary);
        f << j.dump(2) << "\n";
        if (!f) return fail(sidecar.string() + ": cannot write");
        f.close();
        std::error_code ec;
        fs::rename(tmp, sidecar, ec);
        if (ec) return fail(sidecar.string() + ": cannot write (" + ec.message() + ")");
    }
    std::fprintf(stderr, "slosh: wrote %s (%dx%d), %s%s\n", out.string().c_str(), atlas->width, atlas->height,
                 sidecar.string().c_str(), o.motion ? (", " + motion_path.string()).c_str() : "");
    return check_validation(s);
}

}  // namespace slosh::cli
