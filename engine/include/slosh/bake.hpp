#pragma once
// Flipbooks for game engines (Niagara, VFX Graph, Shuriken sprite sheets): rendered frames
// packed into one atlas, a seamless loop made by cross-fading the frames after the end into the
// start, and motion vectors for flipbook frame blending. `slosh bake` uses these; a game's tools
// can too.
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>

#include "slosh/image.hpp"
#include "slosh/result.hpp"
#include "slosh/snapshot.hpp"

namespace slosh {

// Tile k at column k % columns, row k / columns (row 0 at the top); every tile must have the
// size of tiles[0]; cells past tiles.size() stay transparent black. frame = tiles[0].frame.
Result<Image> make_atlas(const std::vector<Image>& tiles, int columns, int rows);

// (1 − t)·a + t·b, blended with premultiplied alpha in linear light (the renderer's gamma 2.2)
// and written back as straight alpha, gamma-encoded, like every frame. a and b: the same size.
Image cross_fade(const Image& a, const Image& b, double t);

// The weight of the start in tile i < overlap of a loop: (i + 1) / (overlap + 1).
double loop_weight(int i, int overlap);
// A seamless loop of n = frames.size() − overlap tiles: tile i < overlap is
// cross_fade(frames[n + i], frames[i], loop_weight(i, overlap)) — the frames after the end
// fading into the start — and tile i >= overlap is frames[i]. The last tile, frames[n − 1], is
// then followed (wrapping) by a tile that is mostly frames[n], its real successor.
// Needs 0 <= overlap < frames.size() − overlap.
std::vector<Image> loop_frames(const std::vector<Image>& frames, int overlap);

// Motion for flipbook blending: per pixel of a width x height tile (row 0 at the top), the
// displacement over one tile interval `seconds`, in the tile's UV (u right, v down):
// d = (vx·seconds / domain.x, −vy·seconds / domain.y).
struct MotionField {
    int width = 0, height = 0;
    std::vector<glm::vec2> d;
};
// From the grid's cell-centred velocity, bilinear at each pixel centre (zero without a velocity field).
MotionField grid_motion(const GridSnapshot& s, float cell_size, int width, int height, double seconds);
// From the particles: their velocity interpolated with the 2D poly6 kernel of radius h
// (Σ m/ρ W v / Σ m/ρ W), times the liquid's coverage as the renderer draws it
// (smoothstep(0.3, 0.55, Σ m/ρ W)), which `coverage` receives when given.
MotionField particle_motion(const ParticleSnapshot& s, float h, glm::vec2 domain, int width, int height,
                            double seconds, std::vector<float>* coverage = nullptr);
// Where the liquid covers a pixel (coverage c), its motion; elsewhere the grid's: c·p + (1 − c)·g.
MotionField combine_motion(const MotionField& particles, const std::vector<float>& coverage, const MotionField& grid);
// (1 − t)·a + t·b, as cross_fade for loops.
MotionField blend_motion(const MotionField& a, const MotionField& b, double t);
// The largest |du| or |dv| of the field.
float max_displacement(const MotionField& m);
// RGBA8: R = 0.5 + scale·du, G = 0.5 + scale·dv (each clamped to [0, 1], rounded to 8 bits),
// B = 0, A = 1. No gamma: the bytes are linear data.
Image encode_motion(const MotionField& m, float scale);

// Writes a PNG (RGBA8) to a temporary name and renames it.
Result<bool> write_png(const std::filesystem::path& path, const Image& image);

}  // namespace slosh
