#include "slosh/output.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <system_error>

#include <unistd.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO_EXTRA
#include <stb_image_write.h>

namespace slosh {

namespace fs = std::filesystem;

fs::path frame_path(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    return dir / name;
}

bool is_output_file(const fs::path& p) {
    const std::string name = p.filename().string(), ext = p.extension().string();
    auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
    return (starts("frame_") && (ext == ".png" || ext == ".npy")) || (starts("obstacles_") && ext == ".png") ||
           (starts("grid_") && (ext == ".vti" || ext == ".vtu")) ||
           (starts("particles_") && (ext == ".vtp" || ext == ".vtu")) || name == "grid.pvd" || name == "particles.pvd" ||
           name == "run.csv" || name == "run.json" || name == "player.csv";
}

std::vector<fs::path> old_frames(const fs::path& dir) {
    std::vector<fs::path> old;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return old;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && is_output_file(e.path())) old.push_back(e.path());
    std::sort(old.begin(), old.end());
    return old;
}

Result<bool> check_output_dir(const fs::path& dir, bool overwrite) {
    std::error_code ec;
    if (dir.empty())
        return Result<bool>::failure(ErrorKind::Io, "the output folder is an empty path; allowed: a folder name, e.g. frames");
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        return Result<bool>::failure(ErrorKind::Io, dir.string() + ": exists and is not a folder; allowed: a folder for the frames");
    // The folder, or the nearest ancestor that exists, must take new files.
    fs::path probe = fs::absolute(dir, ec);
    while (!probe.empty() && !fs::exists(probe, ec) && probe.has_parent_path() && probe.parent_path() != probe)
        probe = probe.parent_path();
    if (!fs::is_directory(probe, ec) || ::access(probe.c_str(), W_OK | X_OK) != 0)
        return Result<bool>::failure(ErrorKind::Io, dir.string() + ": cannot be written (" + probe.string() +
                                                        " is not a writable folder); allowed: a folder this user can write");
    const std::vector<fs::path> old = old_frames(dir);
    if (!old.empty() && !overwrite)
        return Result<bool>::failure(ErrorKind::Io, dir.string() + ": already holds " + std::to_string(old.size()) +
                                     " frame file(s) (e.g. " + old.front().filename().string() +
                                     "); allowed: an empty folder, or pass --overwrite to replace them");
    return true;
}

Result<bool> prepare_output_dir(const fs::path& dir, bool overwrite) {
    if (auto r = check_output_dir(dir, overwrite); !r) return r;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return Result<bool>::failure(ErrorKind::Io, dir.string() + ": cannot create the folder (" + ec.message() + ")");
    for (const fs::path& p : old_frames(dir)) fs::remove(p, ec);
    return true;
}

FrameWriter::FrameWriter(fs::path dir, bool overwrite, std::size_t max_queued)
    : dir_(std::move(dir)), overwrite_(overwrite), max_queued_(max_queued), worker_([this] { run(); }) {}

FrameWriter::~FrameWriter() { close(); }

void FrameWriter::write(Image image) {
    if (!prepared_) {
        prepared_ = true;
        if (auto r = prepare_output_dir(dir_, overwrite_); !r) {
            std::lock_guard lock(mutex_);
            if (error_.empty()) error_ = r.error();
        }
    }
    std::unique_lock lock(mutex_);
    if (!error_.empty()) return;   // the folder could not be prepared: nothing more is written
    changed_.wait(lock, [&] { return queue_.size() < max_queued_; });
    queue_.push_back(std::move(image));
    changed_.notify_all();
}

void FrameWriter::run() {
    for (;;) {
        Image img;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return closing_ || !queue_.empty(); });
            if (queue_.empty()) return;
            img = std::move(queue_.front());
            queue_.pop_front();
            changed_.notify_all();
        }
        // The obstacle layer first: a frame counts as written once its frame_ file is there.
        std::string error;
        auto png = [&](const fs::path& final_path, const std::vector<std::uint8_t>& rgba) {
            const fs::path tmp = fs::path(final_path.string() + ".tmp");
            const bool ok = stbi_write_png(tmp.c_str(), img.width, img.height, 4, rgba.data(), img.width * 4) != 0;
            std::error_code ec;
            if (ok) fs::rename(tmp, final_path, ec);
            if (!ok || ec) {
                error = final_path.string() + ": cannot write the PNG" + (ec ? " (" + ec.message() + ")" : "");
                fs::remove(tmp, ec);
            }
            return error.empty();
        };
        char name[32];
        std::snprintf(name, sizeof(name), "obstacles_%05d.png", img.frame);
        if (img.obstacles.empty() || png(dir_ / name, img.obstacles)) png(frame_path(dir_, img.frame), img.rgba);
        std::lock_guard lock(mutex_);
        if (!error.empty()) {
            if (error_.empty()) error_ = error;
        } else {
            ++written_;
        }
    }
}

Result<int> FrameWriter::close() {
    {
        std::lock_guard lock(mutex_);
        closing_ = true;
        changed_.notify_all();
    }
    if (worker_.joinable()) worker_.join();
    if (!error_.empty()) return Result<int>::failure(ErrorKind::Io, error_);
    return written_;
}

Result<bool> write_npy(const fs::path& path, const float* data, const std::vector<std::size_t>& shape) {
    std::string dims;
    std::size_t count = 1;
    for (std::size_t d : shape) {
        dims += std::to_string(d) + ",";
        count *= d;
    }
    if (shape.size() > 1) dims.pop_back();
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
    // magic(6) + version(2) + header length(2) + header, padded with spaces to 64 bytes, ending in '\n'.
    const std::size_t total = 10 + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    const fs::path tmp = fs::path(path.string() + ".tmp");
    {
        std::ofstream out(tmp, std::ios::binary);
        const char magic[8] = {'\x93', 'N', 'U', 'M', 'P', 'Y', 1, 0};
        out.write(magic, 8);
        const std::uint16_t len = std::uint16_t(header.size());
        const char len_bytes[2] = {char(len & 0xff), char(len >> 8)};
        out.write(len_bytes, 2);
        out.write(header.data(), std::streamsize(header.size()));
        out.write(reinterpret_cast<const char*>(data), std::streamsize(count * sizeof(float)));
        if (!out) return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot write the .npy file");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot write the .npy file (" + ec.message() + ")");
    return true;
}

Result<NpyArray> read_npy(const fs::path& path) {
    using R = Result<NpyArray>;
    const std::string name = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) return R::failure(ErrorKind::Io, name + ": cannot open the .npy file");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto bad = [&](const std::string& what) {
        return R::failure(ErrorKind::Io, name + ": not a float32 .npy array: " + what +
                                             "; allowed: NumPy format 1.x or 2.x, dtype '<f4', C order");
    };
    if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return bad("no NumPy magic");
    const int major = static_cast<unsigned char>(bytes[6]);
    std::size_t header_len = 0, start = 0;
    const auto byte = [&](std::size_t k) { return std::size_t(static_cast<unsigned char>(bytes[k])); };
    if (major == 1) {
        header_len = byte(8) | byte(9) << 8;
        start = 10;
    } else if (major == 2 || major == 3) {
        if (bytes.size() < 12) return bad("a truncated header");
        header_len = byte(8) | byte(9) << 8 | byte(10) << 16 | byte(11) << 24;
        start = 12;
    } else {
        return bad("format version " + std::to_string(major));
    }
    if (bytes.size() < start + header_len) return bad("a truncated header");
    const std::string header = bytes.substr(start, header_len);
    std::smatch m;
    if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'"))) return bad("no 'descr'");
    if (m[1] != "<f4") return bad("dtype '" + m[1].str() + "'");
    if (std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True"))) return bad("Fortran order");
    if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)"))) return bad("no 'shape'");
    NpyArray a;
    std::size_t count = 1;
    const std::string dims = m[1].str();
    const std::regex number("[0-9]+");
    for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it) {
        const std::size_t d = std::stoull(it->str());
        if (d > (std::size_t(1) << 31)) return bad("a dimension of " + it->str());
        a.shape.push_back(d);
        count *= d;
        if (count > (std::size_t(1) << 31)) return bad("more than 2^31 values");
    }
    const std::size_t at = start + header_len;
    if (bytes.size() != at + count * sizeof(float))
        return bad(std::to_string(bytes.size() - at) + " data bytes for " + std::to_string(count) + " float32 values");
    a.data.resize(count);
    std::memcpy(a.data.data(), bytes.data() + at, count * sizeof(float));
    return a;
}

Result<bool> dump_grid(const fs::path& dir, const std::string& stem, const GridSnapshot& s) {
    const std::vector<std::size_t> shape{std::size_t(s.height + 2), std::size_t(s.width + 2)};
    auto one = [&](const std::string& field, const std::vector<float>& v) -> Result<bool> {
        if (v.empty()) return true;
        return write_npy(dir / (stem + "_" + field + ".npy"), v.data(), shape);
    };
    for (auto [name, field] : {std::pair<const char*, const std::vector<float>*>{"u", &s.u},
                               {"v", &s.v},
                               {"pressure", &s.pressure}})
        if (auto r = one(name, *field); !r) return r;
    for (std::size_t l = 0; l < s.dye.size(); ++l)
        if (auto r = one("dye" + std::to_string(l), s.dye[l]); !r) return r;
    return true;
}

Result<bool> dump_particles(const fs::path& dir, const std::string& stem, const ParticleSnapshot& s) {
    return write_npy(dir / (stem + "_particles.npy"), s.rows.data(), {s.count, 8});
}

}  // namespace slosh
