#include "scene/json_reader.hpp"

#include <algorithm>
#include <cfloat>

namespace slosh::scene {

// ---- The document: limits, then the parser, then (on failure) the locator ---------------

namespace {

// "line L, column C" (1-based, columns in bytes) of byte `at`.
std::string line_column(std::string_view text, std::size_t at) {
    at = std::min(at, text.size());
    const std::string_view before = text.substr(0, at);
    const auto line = 1 + std::count(before.begin(), before.end(), '\n');
    const std::size_t newline = before.rfind('\n');
    const std::size_t column = at - (newline == std::string_view::npos ? 0 : newline + 1) + 1;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// The first byte that breaks a limit the parser cannot be trusted with: a NUL byte (the
// parser may stop there and accept what came before) or nesting past kMaxJsonDepth (the
// printer recurses). One pass, no recursion, strings skipped. Also counts the newlines, tabs
// and carriage returns outside strings (see read_document).
std::optional<DocumentError> check_limits(std::string_view text, std::size_t& control_space) {
    control_space = 0;
    if (text.size() > kMaxSceneBytes)
        return DocumentError{std::nullopt, "the text is " + std::to_string(text.size()) + " bytes",
                             "at most " + std::to_string(kMaxSceneBytes) + " bytes (kMaxSceneBytes)"};
    int depth = 0;
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\0')
            return DocumentError{std::nullopt, line_column(text, i) + ": a NUL byte",
                                 "JSON text (RFC 8259) without NUL bytes"};
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '\n' || c == '\t' || c == '\r') {
            ++control_space;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth)
                return DocumentError{std::nullopt,
                                     line_column(text, i) + ": arrays and objects nested deeper than " +
                                         std::to_string(kMaxJsonDepth) + " levels",
                                     "at most " + std::to_string(kMaxJsonDepth) + " levels of nesting (kMaxJsonDepth)"};
        } else if (c == ']' || c == '}') {
            depth = std::max(0, depth - 1);
        }
    }
    return std::nullopt;
}

// Re-reads text that failed to parse, to say where. nlohmann's DOM parser reports a number
// overflow (1e999) without a position, so this SAX pass records the byte offset and the key
// path of the value being read when the parser gives up. The path is built once, at the
// error, in time linear in the depth (which check_limits has bounded anyway).
class ErrorLocator final : public json::json_sax_t {
public:
    std::size_t bytes_read = 0;
    std::string token, message;
    KeyPath path;
    int id = 0;

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return enter(false); }
    bool key(string_t& k) override {
        levels_.back().key = k;
        return true;
    }
    bool end_object() override { return leave(); }
    bool start_array(std::size_t) override { return enter(true); }
    bool end_array() override { return leave(); }

    bool parse_error(std::size_t position, const std::string& last_token, const json::exception& e) override {
        bytes_read = position;
        token = last_token;
        id = e.id;
        // "[json.exception.parse_error.101] parse error at line 1, column 7: <message>"
        const std::string_view what = e.what();
        const std::size_t colon = what.find(": ");
        message = colon == std::string_view::npos ? what : what.substr(colon + 2);
        for (const Level& level : levels_) {
            if (level.array) path.push_index(level.index);
            else path.push_key(level.key);
        }
        return false;
    }

private:
    struct Level {
        bool array = false;
        std::string key;        // objects: the key being read
        std::size_t index = 0;  // arrays: the element being read
    };
    bool enter(bool array) {
        levels_.push_back({array, {}, 0});
        return true;
    }
    bool leave() {
        if (!levels_.empty()) levels_.pop_back();
        return value();
    }
    // A complete value was read: the enclosing array moves to its next element.
    bool value() {
        if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
        return true;
    }
    std::vector<Level> levels_;
};

// The parser's message with its "last read: '...'" token cut to kEchoChars (a file of 5 MB
// of newlines would otherwise be echoed whole).
std::string shorten_parser_message(const std::string& message) {
    static constexpr std::string_view kLastRead = "last read: '";
    const std::size_t start = message.find(kLastRead);
    if (start == std::string::npos) return clip(escape(message), 200);
    const std::size_t token = start + kLastRead.size();
    const std::size_t end = message.rfind('\'');
    if (end == std::string::npos || end < token) return clip(escape(message), 200);
    return escape(message.substr(0, token)) + clip(escape(message.substr(token, end - token))) + "'" +
           clip(escape(message.substr(end + 1)), 100);
}

// `parsed` is the text the parser read (`text` itself, or a copy with the same bytes at the
// same offsets, see read_document); positions are reported in `text`.
DocumentError malformed_json_error(std::string_view text, std::string_view parsed, const json::exception& e) {
    constexpr int kNumberOverflow = 406;  // out_of_range.406: a number beyond double's range
    if (e.id == kNumberOverflow) {
        ErrorLocator where;   // the DOM parser says neither where nor which key
        json::sax_parse(parsed.begin(), parsed.end(), &where);
        return {where.path, clip(escape(where.token)) + " is not a finite number",
                "a finite number (magnitude below 1.8e308)"};
    }
    // "[json.exception.parse_error.101] parse error at line 1, column 7: <message>"
    const std::string_view what = e.what();
    const std::size_t colon = what.find(": ");
    const std::string message(colon == std::string_view::npos ? what : what.substr(colon + 2));
    const auto* parse_error = dynamic_cast<const json::parse_error*>(&e);
    const std::size_t bytes_read = parse_error ? parse_error->byte : 0;
    const std::size_t at = bytes_read > 0 ? bytes_read - 1 : 0;  // the last byte read
    return {std::nullopt, line_column(text, at) + ": " + shorten_parser_message(message), "valid JSON (RFC 8259)"};
}

}  // namespace

std::optional<DocumentError> read_document(std::string_view text, json& out) {
    std::size_t control_space = 0;
    if (auto e = check_limits(text, control_space)) return e;
    // On an error the parser spells out every newline, tab and carriage return it read since
    // the last token ("<U+000A>", one snprintf each: 0.3 s per MB). Past 64 KiB of them they
    // are parsed as spaces: the same bytes at the same offsets (positions are counted in the
    // original), the same document, a short error.
    std::string spaced;
    std::string_view parsed = text;
    if (control_space > 65536) {
        spaced.assign(text);
        bool in_string = false, escaped = false;
        for (char& c : spaced) {
            if (in_string) {
                if (escaped) escaped = false;
                else if (c == '\\') escaped = true;
                else if (c == '"') in_string = false;
            } else if (c == '"') {
                in_string = true;
            } else if (c == '\n' || c == '\t' || c == '\r') {
                c = ' ';
            }
        }
        parsed = spaced;
    }
    try {
        out = json::parse(parsed.begin(), parsed.end());
    } catch (const json::exception& e) {
        return malformed_json_error(text, parsed, e);
    }
    return std::nullopt;
}

Document parse_document(std::string_view text, std::string_view source) {
    Document d;
    if (auto e = read_document(text, d.value)) {
        d.error = e->path ? format_error(source, {*e->path, e->what, e->allowed})
                          : format_message(source, e->what, e->allowed);
    }
    return d;
}

// ---- Values as the file spells them -----------------------------------------------------

namespace {

// Compact JSON of `v`, stopping once `out` is past `budget` bytes: never the whole of a
// huge value, and never deeper than the budget allows.
void write_json(std::string& out, const json& v, std::size_t budget) {
    if (out.size() > budget) return;
    switch (v.type()) {
    case json::value_t::string: {
        const auto& s = v.get_ref<const std::string&>();
        out += escape(std::string_view(s).substr(0, budget + 1), true);
        break;
    }
    case json::value_t::array: {
        out += '[';
        bool first = true;
        for (const json& e : v) {
            if (out.size() > budget) return;
            if (!first) out += ',';
            first = false;
            write_json(out, e, budget);
        }
        out += ']';
        break;
    }
    case json::value_t::object: {
        out += '{';
        bool first = true;
        for (const auto& [k, e] : v.items()) {
            if (out.size() > budget) return;
            if (!first) out += ',';
            first = false;
            out += escape(std::string_view(k).substr(0, budget + 1), true);
            out += ':';
            write_json(out, e, budget);
        }
        out += '}';
        break;
    }
    default:  // numbers, booleans, null: short
        out += v.dump();
    }
}

}  // namespace

std::string show(const json& v) {
    std::string out;
    write_json(out, v, kEchoChars);
    return clip(std::move(out));
}

std::string describe(const json& v) { return v.is_null() ? "null" : std::string(v.type_name()) + " " + show(v); }

// ---- Ranges -------------------------------------------------------------------------------

std::string Bounds::describe(std::string_view noun) const {
    std::string text(noun);
    if (lo == -kInf && hi == kInf) return text + note;
    if (hi == kInf) return text + (lo_open ? " > " : " >= ") + format_number(lo) + note;
    if (lo == -kInf) return text + (hi_open ? " < " : " <= ") + format_number(hi) + note;
    return text + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]") + note;
}

std::string IntRange::describe() const {
    if (!allowed.empty()) return allowed;
    return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string RefSpec::allowed() const {
    if (names.empty())
        return "a " + std::string(noun) + " defined in " + std::string(list) + " (none are defined)";
    std::string list_text;
    for (const std::string& n : names) list_text += (list_text.empty() ? "" : ", ") + clip(escape(n), 20);
    return "a " + std::string(noun) + " name (" + list_text + ") or an index in [0, " +
           std::to_string(names.size() - 1) + "]";
}

// ---- The Reader ---------------------------------------------------------------------------

void Reader::fail(std::string_view key, std::string what, std::string allowed) const {
    throw SceneError{key.empty() ? path_ : path_.key(key), std::move(what), std::move(allowed)};
}

void Reader::fail_here(std::string what, std::string allowed) const {
    throw SceneError{path_, std::move(what), std::move(allowed)};
}

void Reader::expect_type(bool ok, std::string_view expected, const std::string& allowed) const {
    if (!ok) fail_here("expected " + std::string(expected) + ", got " + describe(*node_), allowed);
}

const json* Reader::get(std::string_view key, Need need, const std::string& allowed) const {
    const auto it = node_->find(key);
    if (it != node_->end()) return &*it;
    if (need == Need::Required) fail(key, "required key is missing", allowed);
    return nullptr;
}

void Reader::keys(std::initializer_list<std::string_view> allowed) const {
    std::string list;
    for (std::string_view key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
    expect_type(node_->is_object(), "an object", "an object with keys " + list);
    for (const auto& [key, value] : node_->items()) {
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) fail(key, "unknown key", list);
    }
}

float Reader::to_float(const Bounds& b) const {
    const std::string allowed = b.describe();
    expect_type(node_->is_number(), "a number", allowed);
    const double v = node_->get<double>();
    // The JSON parser already rejects 1e999; a double past float's range is refused here
    // (converting it would be undefined), one that rounds to 0 is left to the rules.
    if (!(std::abs(v) <= double(FLT_MAX)))
        fail_here(show(*node_) + " does not fit a 32-bit float", allowed + " of magnitude <= 3.4e38");
    return float(v);
}

long long Reader::to_integer(const IntRange& r) const {
    const std::string allowed = r.describe();
    expect_type(node_->is_number_integer(), "an integer", allowed);
    // Beyond an int the value is out of any range a scene has: say so with the rule's words.
    if (node_->is_number_unsigned()) {
        const auto u = node_->get<std::uint64_t>();
        if (u > std::uint64_t(std::numeric_limits<int>::max())) fail_here(show(*node_) + " is out of range", allowed);
        return static_cast<long long>(u);
    }
    const auto i = node_->get<std::int64_t>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
        fail_here(show(*node_) + " is out of range", allowed);
    return i;
}

glm::vec2 Reader::to_vec2(const std::string& allowed) const {
    expect_type(node_->is_array(), "an array", allowed);
    if (node_->size() != 2)
        fail_here("expected 2 entries, got " + std::to_string(node_->size()), allowed);
    glm::vec2 out;
    for (std::size_t k = 0; k < 2; ++k) out[int(k)] = Reader(&(*node_)[k], path_.index(k)).to_float(kAnyNumber);
    return out;
}

void Reader::number(std::string_view key, float& out, const Bounds& b, Need need) const {
    if (const json* v = get(key, need, b.describe())) out = at(key, *v).to_float(b);
}

void Reader::number(std::string_view key, double& out, const Bounds& b, Need need) const {
    if (const json* v = get(key, need, b.describe())) {
        at(key, *v).expect_type(v->is_number(), "a number", b.describe());
        out = v->get<double>();
    }
}

void Reader::optional_number(std::string_view key, std::optional<double>& out, const Bounds& b) const {
    if (const json* v = get(key, Need::Optional, b.describe())) {
        at(key, *v).expect_type(v->is_number(), "a number", b.describe());
        out = v->get<double>();
    }
}

void Reader::optional_boolean(std::string_view key, std::optional<bool>& out) const {
    if (const json* v = get(key, Need::Optional, "true or false")) {
        at(key, *v).expect_type(v->is_boolean(), "true or false", "true or false");
        out = v->get<bool>();
    }
}

void Reader::integer(std::string_view key, int& out, const IntRange& r, Need need) const {
    if (const json* v = get(key, need, r.describe())) out = int(at(key, *v).to_integer(r));
}

void Reader::uint64(std::string_view key, std::uint64_t& out) const {
    const std::string allowed = "an integer in [0, 18446744073709551615]";
    const json* v = get(key, Need::Optional, allowed);
    if (!v) return;
    const Reader r = at(key, *v);
    r.expect_type(v->is_number_integer(), "an integer", allowed);
    if (!v->is_number_unsigned()) r.fail_here(show(*v) + " is out of range", allowed);
    out = v->get<std::uint64_t>();
}

void Reader::boolean(std::string_view key, bool& out) const {
    const json* v = get(key, Need::Optional, "true or false");
    if (!v) return;
    at(key, *v).expect_type(v->is_boolean(), "true or false", "true or false");
    out = v->get<bool>();
}

void Reader::text(std::string_view key, std::string& out, const std::string& allowed, Need need) const {
    const json* v = get(key, need, allowed);
    if (!v) return;
    at(key, *v).expect_type(v->is_string(), "a string", allowed);
    out = v->get<std::string>();
}

void Reader::vec2(std::string_view key, glm::vec2& out, const std::string& shape, Need need) const {
    const std::string allowed = shape + ", each a number";
    if (const json* v = get(key, need, allowed)) out = at(key, *v).to_vec2(allowed);
}

void Reader::vec2(std::string_view key, glm::dvec2& out, const std::string& shape, Need need) const {
    const std::string allowed = shape + ", each a number";
    const json* v = get(key, need, allowed);
    if (!v) return;
    const Reader r = at(key, *v);
    r.expect_type(v->is_array(), "an array", allowed);
    if (v->size() != 2) r.fail_here("expected 2 entries, got " + std::to_string(v->size()), allowed);
    for (std::size_t k = 0; k < 2; ++k) {
        const json& e = (*v)[k];
        Reader(&e, r.path_.index(k)).expect_type(e.is_number(), "a number", allowed);
        out[int(k)] = e.get<double>();
    }
}

void Reader::pair(std::string_view key, glm::vec2& out, const std::string& allowed, Need need) const {
    if (const json* v = get(key, need, allowed)) out = at(key, *v).to_vec2(allowed);
}

void Reader::point(std::string_view key, glm::vec2& out, glm::vec2 domain, Need need) const {
    const std::string allowed = "[x, y] in m, inside the domain " + domain_text(domain);
    if (const json* v = get(key, need, allowed)) out = at(key, *v).to_vec2(allowed);
}

void Reader::color(std::string_view key, glm::vec3& out) const {
    const std::string allowed = "[r, g, b], each " + kUnit.describe();
    const json* v = get(key, Need::Optional, allowed);
    if (!v) return;
    const Reader r = at(key, *v);
    r.expect_type(v->is_array(), "an array", allowed);
    if (v->size() != 3) r.fail_here("expected 3 entries, got " + std::to_string(v->size()), allowed);
    for (std::size_t k = 0; k < 3; ++k) out[int(k)] = Reader(&(*v)[k], r.path_.index(k)).to_float(kUnit);
}

void Reader::size(std::string_view key, int& w, int& h, const IntRange& range, const std::string& shape,
                  Need need) const {
    const std::string allowed = shape + ", each " + range.describe();
    const json* v = get(key, need, allowed);
    if (!v) return;
    const Reader r = at(key, *v);
    r.expect_type(v->is_array(), "an array", allowed);
    if (v->size() != 2) r.fail_here("expected 2 entries, got " + std::to_string(v->size()), allowed);
    w = int(Reader(&(*v)[0], r.path_.index(0)).to_integer(range));
    h = int(Reader(&(*v)[1], r.path_.index(1)).to_integer(range));
}

void Reader::value_text(std::string& out, const std::string& allowed) const {
    expect_type(node_->is_string(), "a string", allowed);
    out = node_->get<std::string>();
}

void Reader::references(std::string_view key, std::vector<int>& out, const RefSpec& spec, std::size_t max) const {
    const std::string allowed = "an array of at most " + std::to_string(max) + " of: " + spec.allowed();
    const json* v = get(key, Need::Optional, allowed);
    if (!v) return;
    const Reader r = at(key, *v);
    r.expect_type(v->is_array(), "an array", allowed);
    if (v->size() > max) r.fail_here(std::to_string(v->size()) + " entries are too many", allowed);
    out.assign(v->size(), 0);
    // Each entry read as a one-key object would be: through reference(), at its index.
    for (std::size_t i = 0; i < v->size(); ++i) {
        const json holder = json::object({{"ref", (*v)[i]}});
        Reader item(&holder, r.path_);
        try {
            item.reference("ref", out[i], spec);
        } catch (SceneError& e) {
            e.path = r.path_.index(i);
            throw;
        }
    }
}

void Reader::reference(std::string_view key, int& out, const RefSpec& spec) const {
    const json* v = get(key, Need::Optional, "");
    if (!v) return;
    const Reader r = at(key, *v);
    const std::string allowed = spec.allowed();
    if (!v->is_string()) {
        out = int(r.to_integer({std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), allowed}));
        return;
    }
    const auto& name = v->get_ref<const std::string&>();
    for (std::size_t k = 0; k < spec.names.size(); ++k) {
        if (spec.names[k] == name) {
            out = int(k);
            return;
        }
    }
    r.fail_here("unknown " + std::string(spec.noun) + " " + show(*v), allowed);
}

}  // namespace slosh::scene
