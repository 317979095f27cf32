#include "scene/file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "scene/text.hpp"
#include "slosh/scene.hpp"

namespace slosh::scene {

Result<std::string> read_file(const std::filesystem::path& path, std::string_view allowed) {
    using R = Result<std::string>;
    const std::string source = path.string();
    const auto cannot_read = [&](int err) {
        return R::failure(ErrorKind::Io, format_message(source, std::string("cannot read the file (") + std::strerror(err) + ")",
                                                        allowed));
    };
    errno = 0;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(source.c_str(), "rb"), &std::fclose);
    if (!file) return cannot_read(errno);
    std::string text;
    char buffer[65536];
    while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get())) {
        text.append(buffer, n);
        if (text.size() > kMaxSceneBytes)
            return R::failure(ErrorKind::BadScene,
                              format_message(source, "the file is larger than " + std::to_string(kMaxSceneBytes) + " bytes",
                                             "at most " + std::to_string(kMaxSceneBytes) + " bytes (kMaxSceneBytes)"));
    }
    if (std::ferror(file.get())) return cannot_read(errno);  // e.g. EISDIR for a directory
    return text;
}

}  // namespace slosh::scene
