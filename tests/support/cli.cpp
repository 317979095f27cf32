#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <sstream>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>

namespace fs = std::filesystem;

namespace slosh::test {

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    for (int attempt = 0;; ++attempt) {
        const fs::path p = fs::temp_directory_path() /
                           ("slosh_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
                            std::to_string(rd() % 1000000u));
        std::error_code ec;
        if (fs::create_directory(p, ec)) {
            path_ = p;
            return;
        }
        if (attempt > 100) FAIL("cannot create a temporary folder: " << p << " (" << ec.message() << ")");
    }
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'')
            q += "'\\''";
        else
            q += c;
    }
    q += '\'';
    return q;
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
    REQUIRE(out.good());
}

Outcome run_program(const std::string& program, const std::vector<std::string>& args, const TempDir& dir) {
    static int n = 0;
    const int id = n++;
    const fs::path out_file = dir / ("stdout_" + std::to_string(id) + ".txt");
    const fs::path err_file = dir / ("stderr_" + std::to_string(id) + ".txt");
    std::string cmd = "cd ";
    cmd += shell_quote(dir.path().string());
    cmd += " && SLOSH_VALIDATION=1 ";
    cmd += shell_quote(program);
    for (const std::string& a : args) {
        cmd += ' ';
        cmd += shell_quote(a);
    }
    cmd += " >";
    cmd += shell_quote(out_file.string());
    cmd += " 2>";
    cmd += shell_quote(err_file.string());
    cmd += " </dev/null";
    Outcome o;
    o.command = cmd;
    const int status = std::system(cmd.c_str());
    o.rc = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    o.out = read_text(out_file);
    o.err = read_text(err_file);
    std::error_code ec;
    fs::remove(out_file, ec);
    fs::remove(err_file, ec);
    return o;
}

Outcome run_cli(const std::vector<std::string>& args, const TempDir& dir) { return run_program(SLOSH_CLI, args, dir); }


namespace {
std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 | std::uint32_t(b[at + 2]) << 8 |
           std::uint32_t(b[at + 3]);
}

}  // namespace

// A PNG with the 8-byte signature and an IHDR chunk of the given size.
void check_png(const fs::path& p, int width, int height) {
    INFO("PNG " << p);
    REQUIRE(fs::is_regular_file(p));
    const std::vector<std::uint8_t> b = read_bytes(p);
    REQUIRE(b.size() >= 33);   // signature + IHDR chunk (8 + 13 + 4 CRC)
    const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    CHECK(std::memcmp(b.data(), signature, 8) == 0);
    CHECK(be32(b, 8) == 13);
    CHECK(std::memcmp(b.data() + 12, "IHDR", 4) == 0);
    CHECK(be32(b, 16) == std::uint32_t(width));
    CHECK(be32(b, 20) == std::uint32_t(height));
}

std::string frame_name(int f, const std::string& suffix) {
    char name[64];
    std::snprintf(name, sizeof(name), "frame_%05d%s", f, suffix.c_str());
    return name;
}

std::set<std::string> file_names(const fs::path& dir) {
    std::set<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

Rgba read_png(const fs::path& p) {
    INFO("PNG " << p);
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(p.c_str(), &w, &h, &n, 4);
    if (!data) FAIL("cannot decode " << p << ": " << stbi_failure_reason());
    Rgba img{w, h, std::vector<std::uint8_t>(data, data + std::size_t(w) * std::size_t(h) * 4)};
    stbi_image_free(data);
    return img;
}

Npy read_npy(const fs::path& p) {
    INFO("npy " << p);
    const std::vector<std::uint8_t> b = read_bytes(p);
    REQUIRE(b.size() >= 10);
    REQUIRE(std::memcmp(b.data(), "\x93NUMPY", 6) == 0);
    const std::size_t offset = 10 + (std::size_t(b[8]) | std::size_t(b[9]) << 8);
    REQUIRE(b.size() >= offset);
    const std::string header(b.begin() + 10, b.begin() + std::ptrdiff_t(offset));
    REQUIRE(header.find("'<f4'") != std::string::npos);
    std::smatch m;
    REQUIRE(std::regex_search(header, m, std::regex("'shape': \\(([0-9, ]*)\\)")));
    Npy out;
    std::size_t count = 1;
    const std::string dims = m[1].str();
    const std::regex number("[0-9]+");
    for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it) {
        out.shape.push_back(std::stoul(it->str()));
        count *= out.shape.back();
    }
    REQUIRE(b.size() == offset + 4 * count);
    out.values.resize(count);
    if (count) std::memcpy(out.values.data(), b.data() + offset, 4 * count);
    return out;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(read_text(p));
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> fields;
        std::size_t start = 0;
        for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
            fields.push_back(line.substr(start, comma - start));
        fields.push_back(line.substr(start));
        rows.push_back(std::move(fields));
    }
    return rows;
}

}  // namespace slosh::test
