#pragma once
// Errors as values at the edges of the engine (scene parsing, device choice, memory, files):
// a Result holds either a value or an Error — a kind a caller can branch on and a one-sentence
// message a user can act on ("<file>: <key>: <what is wrong>; allowed: <range>").
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace slosh {

enum class ErrorKind {
    NoDriver,      // no Vulkan loader or driver on this machine
    NoDevice,      // drivers, but no device meets slosh's needs (or --device matched none)
    BadScene,      // the scene (file or SceneConfig) breaks a rule of docs/scenes.md
    BadArgument,   // an option or API argument out of range
    OutOfMemory,   // the scene needs more device memory than the device allows
    Io,            // a file or folder cannot be read or written
};

// "no driver", "bad scene", ...: for logs and tests.
std::string_view to_string(ErrorKind kind);

struct Error {
    ErrorKind kind = ErrorKind::BadArgument;
    std::string message;
};

template <class T>
class Result {
public:
    Result(T value) : value_(std::move(value)) {}
    Result(Error error) : error_(std::move(error)) {}
    static Result failure(ErrorKind kind, std::string message) { return Result(Error{kind, std::move(message)}); }

    explicit operator bool() const { return value_.has_value(); }
    bool ok() const { return value_.has_value(); }
    T& value() { return *value_; }
    const T& value() const { return *value_; }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }

    // Only meaningful when !ok().
    const std::string& error() const { return error_.message; }
    ErrorKind kind() const { return error_.kind; }
    const Error& failure_info() const { return error_; }

private:
    std::optional<T> value_;
    Error error_;
};

inline std::string_view to_string(ErrorKind kind) {
    switch (kind) {
    case ErrorKind::NoDriver: return "no driver";
    case ErrorKind::NoDevice: return "no device";
    case ErrorKind::BadScene: return "bad scene";
    case ErrorKind::BadArgument: return "bad argument";
    case ErrorKind::OutOfMemory: return "out of memory";
    case ErrorKind::Io: return "i/o";
    }
    return "error";
}

}  // namespace slosh
