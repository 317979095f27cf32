#include "scene/text.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace slosh::scene {

std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    std::ostringstream s;
    s << v;
    return s.str();
}

namespace {

// "[x<sep>y]" (appended, not "[" + ...: GCC 12 warns falsely on that at -O3, bug 105329).
std::string bracketed(glm::dvec2 v, std::string_view separator) {
    std::string out(1, '[');
    out.append(format_number(v.x)).append(separator).append(format_number(v.y)).append(1, ']');
    return out;
}

}  // namespace

std::string format_vec2(glm::vec2 v) { return bracketed(v, ","); }

std::string format_dvec2(glm::dvec2 v) { return bracketed(v, ","); }

std::string format_pair(glm::vec2 v) { return bracketed(v, ", "); }

std::string domain_text(glm::vec2 size) {
    return "[0, " + format_number(size.x) + "] x [0, " + format_number(size.y) + "]";
}

namespace {

// Length of the valid UTF-8 sequence starting at s[i] and its code point; 0 when invalid.
std::size_t utf8_sequence(std::string_view s, std::size_t i, char32_t& cp) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char b0 = byte(i);
    std::size_t n;
    char32_t min;
    if (b0 >= 0xC2 && b0 <= 0xDF) { n = 2; cp = b0 & 0x1Fu; min = 0x80; }
    else if (b0 >= 0xE0 && b0 <= 0xEF) { n = 3; cp = b0 & 0x0Fu; min = 0x800; }
    else if (b0 >= 0xF0 && b0 <= 0xF4) { n = 4; cp = b0 & 0x07u; min = 0x10000; }
    else return 0;
    if (i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
        cp = (cp << 6) | (byte(i + k) & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    return n;
}

// Code points a terminal may act on: C1 controls, bidirectional controls, line separators.
bool unsafe(char32_t cp) {
    return (cp >= 0x80 && cp <= 0x9F) || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069) ||
           cp == 0x2028 || cp == 0x2029 || cp == 0x200E || cp == 0x200F || cp == 0x061C || cp == 0xFEFF;
}

void hex_byte(std::string& out, unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
}

}  // namespace

bool valid_utf8(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        if (static_cast<unsigned char>(text[i]) < 0x80) {
            ++i;
            continue;
        }
        char32_t cp = 0;
        const std::size_t n = utf8_sequence(text, i, cp);
        if (n == 0) return false;
        i += n;
    }
    return true;
}

std::string escape(std::string_view text, bool quote) {
    std::string out;
    out.reserve(text.size() + 2);
    if (quote) out += '"';
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x80) {
            switch (c) {
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            case '"':
                if (quote) out += "\\\"";
                else out += '"';
                break;
            default:
                if (c < 0x20 || c == 0x7F) hex_byte(out, c);
                else out += char(c);
            }
            ++i;
            continue;
        }
        char32_t cp = 0;
        const std::size_t n = utf8_sequence(text, i, cp);
        if (n == 0) {
            hex_byte(out, c);
            ++i;
        } else if (unsafe(cp)) {
            char buf[16];
            std::snprintf(buf, sizeof buf, "\\u{%x}", unsigned(cp));
            out += buf;
            i += n;
        } else {
            out.append(text.substr(i, n));
            i += n;
        }
    }
    if (quote) out += '"';
    return out;
}

std::string clip(std::string text, std::size_t max) {
    if (text.size() <= max) return text;
    std::size_t cut = max;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;  // not inside a character
    text.resize(cut);
    return text + "…";
}

std::string clip_front(std::string text, std::size_t max) {
    if (text.size() <= max) return text;
    std::size_t start = text.size() - max;
    while (start < text.size() && (static_cast<unsigned char>(text[start]) & 0xC0u) == 0x80u) ++start;
    return "…" + text.substr(start);
}

KeyPath KeyPath::key(std::string_view k) const {
    KeyPath p = *this;
    p.segments_.push_back({std::string(k), 0, false});
    return p;
}

KeyPath KeyPath::index(std::size_t i) const {
    KeyPath p = *this;
    p.segments_.push_back({{}, i, true});
    return p;
}

bool KeyPath::within(const KeyPath& other) const {
    if (other.segments_.size() > segments_.size()) return false;
    for (std::size_t k = 0; k < other.segments_.size(); ++k) {
        const Segment &a = segments_[k], &b = other.segments_[k];
        if (a.is_index != b.is_index || (a.is_index ? a.index != b.index : a.key != b.key)) return false;
    }
    return true;
}

std::string KeyPath::str() const {
    if (segments_.empty()) return "(top level)";
    std::string out;
    for (const Segment& s : segments_) {
        if (s.is_index) {
            out.append(1, '[').append(std::to_string(s.index)).append(1, ']');
        } else {
            if (!out.empty()) out += '.';
            out += clip(escape(s.key));
        }
    }
    return out;
}

std::string show_source(std::string_view source) { return clip_front(escape(source), 160); }

std::string format_message(std::string_view source, std::string_view what, std::string_view allowed) {
    // Every part is escaped where it was made; escaping again keeps any raw byte that slipped
    // through off the terminal and leaves the escapes as they are.
    return clip(escape(show_source(source) + ": " + std::string(what) + "; allowed: " + std::string(allowed)),
                kMessageChars);
}

std::string format_error(std::string_view source, const SceneError& e) {
    return clip(escape(show_source(source) + ": " + e.path.str() + ": " + e.what + "; allowed: " + e.allowed),
                kMessageChars);
}

}  // namespace slosh::scene
