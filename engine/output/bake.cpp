#include "slosh/bake.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <system_error>

#include <stb_image_write.h>

namespace slosh {

namespace fs = std::filesystem;

namespace {

// The renderer's colour space (engine/render/color.hpp, kernels/render.glsl): gamma 2.2.
double decode(std::uint8_t b) { return std::pow(double(b) / 255.0, 2.2); }
std::uint8_t encode(double linear) {
    return std::uint8_t(std::lround(std::pow(std::clamp(linear, 0.0, 1.0), 1.0 / 2.2) * 255.0));
}
std::uint8_t unorm(double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// The world point at the centre of pixel (px, py) of a width x height image of the domain.
glm::dvec2 world(int px, int py, int width, int height, glm::dvec2 domain) {
    return {(px + 0.5) / width * domain.x, (height - py - 0.5) / height * domain.y};
}

}  // namespace

Result<Image> make_atlas(const std::vector<Image>& tiles, int columns, int rows) {
    if (tiles.empty() || columns < 1 || rows < 1 || tiles.size() > std::size_t(columns) * std::size_t(rows))
        return Result<Image>::failure(ErrorKind::BadArgument, "atlas: " + std::to_string(tiles.size()) + " tiles for " +
                                                                  std::to_string(columns) + "x" + std::to_string(rows) +
                                                                  "; allowed: 1 to columns x rows tiles");
    const int w = tiles[0].width, h = tiles[0].height;
    Image atlas{tiles[0].frame, w * columns, h * rows, {}};
    atlas.rgba.assign(std::size_t(atlas.width) * std::size_t(atlas.height) * 4, 0);
    for (std::size_t k = 0; k < tiles.size(); ++k) {
        const Image& t = tiles[k];
        if (t.width != w || t.height != h || t.rgba.size() != std::size_t(w) * std::size_t(h) * 4)
            return Result<Image>::failure(ErrorKind::BadArgument, "atlas: tile " + std::to_string(k) + " is " +
                                                                      std::to_string(t.width) + "x" + std::to_string(t.height) +
                                                                      "; allowed: every tile " + std::to_string(w) + "x" +
                                                                      std::to_string(h));
        const std::size_t x0 = (k % std::size_t(columns)) * std::size_t(w), y0 = (k / std::size_t(columns)) * std::size_t(h);
        for (int y = 0; y < h; ++y)
            std::copy_n(t.rgba.begin() + std::ptrdiff_t(std::size_t(y) * std::size_t(w) * 4), std::size_t(w) * 4,
                        atlas.rgba.begin() + std::ptrdiff_t(((y0 + std::size_t(y)) * std::size_t(atlas.width) + x0) * 4));
    }
    return atlas;
}

Image cross_fade(const Image& a, const Image& b, double t) {
    Image out{a.frame, a.width, a.height, std::vector<std::uint8_t>(a.rgba.size())};
    for (std::size_t p = 0; p + 3 < a.rgba.size(); p += 4) {
        const double aa = a.rgba[p + 3] / 255.0, ab = b.rgba[p + 3] / 255.0;
        const double alpha = (1 - t) * aa + t * ab;
        for (int c = 0; c < 3; ++c) {
            const double premultiplied = (1 - t) * decode(a.rgba[p + std::size_t(c)]) * aa + t * decode(b.rgba[p + std::size_t(c)]) * ab;
            out.rgba[p + std::size_t(c)] = alpha > 0 ? encode(premultiplied / alpha) : 0;
        }
        out.rgba[p + 3] = unorm(alpha);
    }
    return out;
}

double loop_weight(int i, int overlap) { return double(i + 1) / double(overlap + 1); }

std::vector<Image> loop_frames(const std::vector<Image>& frames, int overlap) {
    const int n = int(frames.size()) - overlap;
    std::vector<Image> out;
    for (int i = 0; i < n; ++i) {
        if (i < overlap) {
            Image tile = cross_fade(frames[std::size_t(n + i)], frames[std::size_t(i)], loop_weight(i, overlap));
            tile.frame = frames[std::size_t(i)].frame;
            out.push_back(std::move(tile));
        } else {
            out.push_back(frames[std::size_t(i)]);
        }
    }
    return out;
}

MotionField grid_motion(const GridSnapshot& s, float cell_size, int width, int height, double seconds) {
    MotionField m{width, height, std::vector<glm::vec2>(std::size_t(width) * std::size_t(height), glm::vec2(0.0f))};
    if (s.u.empty()) return m;
    const double h = cell_size;
    const glm::dvec2 domain{s.width * h, s.height * h};
    const int stride = s.width + 2;
    auto sample = [&](const std::vector<float>& f, double gx, double gy) {
        // Cell-centred: cell i has its centre at (i − 0.5) h, so grid coordinate x/h + 0.5.
        gx = std::clamp(gx, 1.0, double(s.width) - 1e-9);
        gy = std::clamp(gy, 1.0, double(s.height) - 1e-9);
        const int i = int(gx), j = int(gy);
        const double fx = gx - i, fy = gy - j;
        auto at = [&](int a, int b) { return double(f[std::size_t(a + stride * b)]); };
        return (1 - fy) * ((1 - fx) * at(i, j) + fx * at(i + 1, j)) + fy * ((1 - fx) * at(i, j + 1) + fx * at(i + 1, j + 1));
    };
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            const glm::dvec2 x = world(px, py, width, height, domain);
            const double gx = x.x / h + 0.5, gy = x.y / h + 0.5;
            m.d[std::size_t(px + width * py)] = {float(sample(s.u, gx, gy) * seconds / domain.x),
                                                 float(-sample(s.v, gx, gy) * seconds / domain.y)};
        }
    return m;
}

MotionField particle_motion(const ParticleSnapshot& s, float h_kernel, glm::vec2 domain_f, int width, int height,
                            double seconds, std::vector<float>* coverage) {
    MotionField m{width, height, std::vector<glm::vec2>(std::size_t(width) * std::size_t(height), glm::vec2(0.0f))};
    if (coverage) coverage->assign(m.d.size(), 0.0f);
    const double h = h_kernel, h2 = h * h, poly6 = 4.0 / (std::numbers::pi * std::pow(h, 8));
    const glm::dvec2 domain(domain_f);
    // A uniform grid of cells of side h over the domain: a pixel's neighbours are in 3 x 3 cells.
    const int cx = std::max(1, int(std::ceil(domain.x / h))), cy = std::max(1, int(std::ceil(domain.y / h)));
    std::vector<std::vector<std::uint32_t>> cells(std::size_t(cx) * std::size_t(cy));
    auto cell_of = [&](double x, double y) {
        return glm::ivec2(std::clamp(int(x / h), 0, cx - 1), std::clamp(int(y / h), 0, cy - 1));
    };
    for (std::size_t i = 0; i < s.count; ++i) {
        const glm::ivec2 c = cell_of(s.rows[8 * i], s.rows[8 * i + 1]);
        cells[std::size_t(c.x + cx * c.y)].push_back(std::uint32_t(i));
    }
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            const glm::dvec2 x = world(px, py, width, height, domain);
            const glm::ivec2 c = cell_of(x.x, x.y);
            double phi = 0, vx = 0, vy = 0;
            for (int b = std::max(0, c.y - 1); b <= std::min(cy - 1, c.y + 1); ++b)
                for (int a = std::max(0, c.x - 1); a <= std::min(cx - 1, c.x + 1); ++a)
                    for (std::uint32_t i : cells[std::size_t(a + cx * b)]) {
                        const float* r = &s.rows[8 * std::size_t(i)];
                        const double dx = x.x - r[0], dy = x.y - r[1], r2 = dx * dx + dy * dy;
                        if (r2 >= h2 || r[4] <= 0 || r[6] <= 0) continue;
                        const double q = h2 - r2, w = double(r[4]) / double(r[6]) * poly6 * q * q * q;
                        phi += w;
                        vx += w * r[2];
                        vy += w * r[3];
                    }
            const std::size_t k = std::size_t(px + width * py);
            if (phi <= 0) continue;
            const double cov = smoothstep(0.3, 0.55, phi);
            m.d[k] = {float(cov * vx / phi * seconds / domain.x), float(-cov * vy / phi * seconds / domain.y)};
            if (coverage) (*coverage)[k] = float(cov);
        }
    return m;
}

MotionField combine_motion(const MotionField& particles, const std::vector<float>& coverage, const MotionField& grid) {
    MotionField m = particles;
    for (std::size_t k = 0; k < m.d.size(); ++k) m.d[k] += (1.0f - coverage[k]) * grid.d[k];
    return m;
}

MotionField blend_motion(const MotionField& a, const MotionField& b, double t) {
    MotionField m = a;
    for (std::size_t k = 0; k < m.d.size(); ++k) m.d[k] = glm::vec2((1 - t) * glm::dvec2(a.d[k]) + t * glm::dvec2(b.d[k]));
    return m;
}

float max_displacement(const MotionField& m) {
    float best = 0;
    for (const glm::vec2& d : m.d) best = std::max({best, std::abs(d.x), std::abs(d.y)});
    return best;
}

Image encode_motion(const MotionField& m, float scale) {
    Image img{0, m.width, m.height, std::vector<std::uint8_t>(m.d.size() * 4)};
    for (std::size_t k = 0; k < m.d.size(); ++k) {
        img.rgba[4 * k] = unorm(0.5 + double(scale) * m.d[k].x);
        img.rgba[4 * k + 1] = unorm(0.5 + double(scale) * m.d[k].y);
        img.rgba[4 * k + 2] = 0;
        img.rgba[4 * k + 3] = 255;
    }
    return img;
}

Result<bool> write_png(const fs::path& path, const Image& image) {
    const fs::path tmp = fs::path(path.string() + ".tmp");
    const bool ok = stbi_write_png(tmp.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4) != 0;
    std::error_code ec;
    if (ok) fs::rename(tmp, path, ec);
    if (!ok || ec) {
        fs::remove(tmp, ec);
        return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot write the PNG" + (ec ? " (" + ec.message() + ")" : ""));
    }
    return true;
}

}  // namespace slosh
