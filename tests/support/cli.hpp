#pragma once
// Helpers for tests that run the built programs (the slosh CLI, the examples) in fresh
// temporary folders with SLOSH_VALIDATION=1, and read what they wrote.
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace slosh::test {

// A fresh folder under the system temp folder, unique per test, removed at the end.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

// 'text' for a POSIX shell.
std::string shell_quote(const std::string& s);
std::string read_text(const std::filesystem::path& p);
std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p);
void write_text(const std::filesystem::path& p, const std::string& text);

struct Outcome {
    int rc = -1;
    std::string out, err;
    std::string command;
};

// Runs `program` with `args` (each one shell-quoted) in `dir` with validation on;
// stdout and stderr go to files in `dir` (never inside an --out folder under test).
Outcome run_program(const std::string& program, const std::vector<std::string>& args, const TempDir& dir);
// The built slosh CLI (SLOSH_CLI).
Outcome run_cli(const std::vector<std::string>& args, const TempDir& dir);

#define REPORT(o) INFO("command: " << (o).command << "\nexit status: " << (o).rc << "\nstdout:\n" << (o).out << "\nstderr:\n" << (o).err)

// A PNG with the 8-byte signature and an IHDR chunk of the given size.
void check_png(const std::filesystem::path& p, int width, int height);
// A PNG decoded to RGBA8 (stb_image); FAILs the test when it cannot be read.
struct Rgba {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    const std::uint8_t* at(int x, int y) const { return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
};
Rgba read_png(const std::filesystem::path& p);

// "frame_00042.png", or with another suffix ("_u.npy").
std::string frame_name(int f, const std::string& suffix = ".png");
std::set<std::string> file_names(const std::filesystem::path& dir);

// A NumPy 1.0 float32 array: its shape and values; FAILs the test when it is not one.
struct Npy {
    std::vector<std::size_t> shape;
    std::vector<float> values;
};
Npy read_npy(const std::filesystem::path& p);

// The rows of a CSV file without quoted fields (header first), split at commas.
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p);

}  // namespace slosh::test
