// Scene parsing and validation (docs/scenes.md).
//
// Errors are values at this edge: a small Reader walks the JSON document carrying
// the key path of the value it reads, and every check that fails throws a
// ParseError that never leaves this file; parse_scene turns it into a Result.
#include "slosh/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

namespace slosh {

bool GridConfig::has_velocity() const {
    const auto non_zero = [](glm::vec2 v) { return v.x != 0.0f || v.y != 0.0f; };
    return std::any_of(emitters.begin(), emitters.end(),
                       [&](const Emitter& e) { return non_zero(e.force); }) ||
           std::any_of(splats.begin(), splats.end(),
                       [&](const Splat& s) { return non_zero(s.velocity); });
}

namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ParseError {
    std::string message;
};

// ---- Formatting --------------------------------------------------------------

std::string format_number(double v) {
    // Whole numbers in full ("4194304", not "4.1943e+06"), others to 6 significant digits.
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    std::ostringstream s;
    s << v;
    return s.str();
}

// A value as the file spells it (shortened), for "… is out of range" and "got …".
std::string show(const json& v) {
    std::string text = v.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

std::string describe(const json& v) {
    return v.is_null() ? "null" : std::string(v.type_name()) + " " + show(v);
}

std::string child_path(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

std::string error(std::string_view source, const std::string& path, const std::string& what,
                  const std::string& allowed) {
    return std::string(source) + ": " + (path.empty() ? "(top level)" : path) + ": " + what +
           "; allowed: " + allowed;
}

// ---- Ranges ------------------------------------------------------------------

// An interval of allowed numbers; either end may be open, the upper one absent.
struct Bounds {
    double lo = -kInf, hi = kInf;
    bool lo_open = false, hi_open = false;

    bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    // "a number", "a number >= 0", "an integer in [2, 8192]", "a number in (0, 1]".
    std::string describe(std::string_view noun) const {
        std::string text(noun);
        if (lo == -kInf) return text;
        if (hi == kInf) return text + (lo_open ? " > " : " >= ") + format_number(lo);
        return text + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " +
               format_number(hi) + (hi_open ? ")" : "]");
    }
};

constexpr Bounds kAnyNumber{};
constexpr Bounds kUnit{0.0, 1.0};
Bounds at_least(double lo) { return {lo, kInf, false, false}; }
Bounds above(double lo) { return {lo, kInf, true, false}; }

// ---- Reader ------------------------------------------------------------------

// One JSON value and its key path ("grid.layers[1].diffusion"). A required key
// that is absent reads as a missing value, which every typed read rejects.
class Reader {
public:
    Reader(const json& node, std::string path, std::string_view source, bool missing = false)
        : node_(&node), path_(std::move(path)), source_(source), missing_(missing) {}

    const json& node() const { return *node_; }

    [[noreturn]] void fail(const std::string& what, const std::string& allowed) const {
        throw ParseError{error(source_, path_, what, allowed)};
    }

    // An object whose keys are all in `allowed`.
    void expect_object(std::initializer_list<std::string_view> allowed) const {
        std::string list;
        for (std::string_view key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
        expect_type(node_->is_object(), "an object", "an object with keys " + list);
        for (const auto& [key, value] : node_->items()) {
            if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
                child(key).fail("unknown key", list);
        }
    }

    std::optional<Reader> find(std::string_view key) const {
        const auto it = node_->find(key);
        if (it == node_->end()) return std::nullopt;
        return child(key);
    }

    Reader required(std::string_view key) const {
        static const json kNothing;
        if (auto r = find(key)) return *r;
        return Reader(kNothing, child_path(path_, key), source_, true);
    }

    // An array of at most `max` entries.
    std::vector<Reader> items(std::size_t max, const std::string& allowed) const {
        expect_type(node_->is_array(), "an array", allowed);
        if (node_->size() > max) fail(std::to_string(node_->size()) + " entries are too many", allowed);
        std::vector<Reader> out;
        for (std::size_t i = 0; i < node_->size(); ++i)
            out.emplace_back((*node_)[i], index_path(path_, i), source_);
        return out;
    }

    // An array of exactly `n` entries.
    std::vector<Reader> tuple(std::size_t n, const std::string& allowed) const {
        expect_type(node_->is_array(), "an array", allowed);
        if (node_->size() != n)
            fail("expected " + std::to_string(n) + " entries, got " + std::to_string(node_->size()),
                 allowed);
        return items(n, allowed);
    }

    // A number in `b` that is also a finite 32-bit float in `b` (so 1e300 and,
    // for "> 0", 1e-50 are rejected). The JSON parser already rejects 1e999.
    float number(const Bounds& b) const {
        const std::string allowed = b.describe("a number");
        expect_type(node_->is_number(), "a number", allowed);
        const double v = node_->get<double>();
        const float f = float(v);
        if (!std::isfinite(f))
            fail(show(*node_) + " does not fit a 32-bit float", allowed + " of magnitude <= 3.4e38");
        if (!b.contains(v) || !b.contains(f)) fail(show(*node_) + " is out of range", allowed);
        return f;
    }

    // An integer literal (no fraction or exponent) in [lo, hi].
    int integer(int lo, int hi, std::string allowed = {}) const {
        if (allowed.empty()) allowed = Bounds{double(lo), double(hi)}.describe("an integer");
        expect_type(node_->is_number_integer(), "an integer", allowed);
        const double v = node_->get<double>();  // exact for every value in range
        if (v < lo || v > hi) fail(show(*node_) + " is out of range", allowed);
        return int(v);
    }

    std::uint64_t uint64() const {
        const std::string allowed = "an integer in [0, 18446744073709551615]";
        expect_type(node_->is_number_integer(), "an integer", allowed);
        if (!node_->is_number_unsigned()) fail(show(*node_) + " is out of range", allowed);
        return node_->get<std::uint64_t>();
    }

    bool boolean() const {
        expect_type(node_->is_boolean(), "true or false", "true or false");
        return node_->get<bool>();
    }

    std::string string(const std::string& allowed) const {
        expect_type(node_->is_string(), "a string", allowed);
        return node_->get<std::string>();
    }

private:
    Reader child(std::string_view key) const {
        return Reader(node_->at(std::string(key)), child_path(path_, key), source_);
    }

    void expect_type(bool ok, std::string_view expected, const std::string& allowed) const {
        if (missing_) fail("required key is missing", allowed);
        if (!ok) fail("expected " + std::string(expected) + ", got " + describe(*node_), allowed);
    }

    const json* node_;
    std::string path_;
    std::string_view source_;
    bool missing_;
};

// ---- Small values ------------------------------------------------------------

glm::vec2 read_vec2(const Reader& r, const std::string& shape) {
    const auto xy = r.tuple(2, shape + ", each a number");
    return {xy[0].number(kAnyNumber), xy[1].number(kAnyNumber)};
}

glm::vec3 read_color(const Reader& r) {
    const auto rgb = r.tuple(3, "[r, g, b], each " + kUnit.describe("a number"));
    return {rgb[0].number(kUnit), rgb[1].number(kUnit), rgb[2].number(kUnit)};
}

std::pair<int, int> read_size(const Reader& r, int lo, int hi, const std::string& shape) {
    const Bounds b{double(lo), double(hi)};
    const auto wh = r.tuple(2, shape + ", each " + b.describe("an integer"));
    return {wh[0].integer(lo, hi), wh[1].integer(lo, hi)};
}

std::string show_vec2(glm::vec2 v) {
    return "[" + format_number(v.x) + ", " + format_number(v.y) + "]";
}

std::string domain_text(glm::vec2 size) {
    return "[0, " + format_number(size.x) + "] x [0, " + format_number(size.y) + "]";
}

// A point in [0, size.x] x [0, size.y] (edges included).
glm::vec2 read_inside(const Reader& r, glm::vec2 size) {
    const std::string allowed = "[x, y] in m, inside the domain " + domain_text(size);
    const glm::vec2 p = read_vec2(r, allowed);
    if (p.x < 0.0f || p.y < 0.0f || p.x > size.x || p.y > size.y)
        r.fail(show(r.node()) + " is outside the domain", allowed);
    return p;
}

glm::vec2 extent(const GridConfig& g) {
    return glm::vec2(float(g.width), float(g.height)) * g.h();
}

// A source's centre, which must lie in the domain [0, W·h] × [0, H·h].
glm::vec2 read_position(const Reader& r, const GridConfig& g) { return read_inside(r, extent(g)); }

// ---- Sections ----------------------------------------------------------------

TimeConfig read_time(const Reader& r) {
    r.expect_object({"dt", "steps_per_frame", "frames"});
    TimeConfig t;
    if (auto v = r.find("dt")) t.dt = v->number(Bounds{0.0, 1.0, true, false});
    if (auto v = r.find("steps_per_frame")) t.steps_per_frame = v->integer(1, 1000);
    if (auto v = r.find("frames")) t.frames = v->integer(1, 100000);
    return t;
}

RenderConfig read_render(const Reader& r) {
    r.expect_object({"size", "background", "obstacle_color", "exposure"});
    RenderConfig c;
    if (auto v = r.find("size"))
        std::tie(c.width, c.height) = read_size(*v, 1, 8192, "[width, height]");
    if (auto v = r.find("background")) c.background = read_color(*v);
    if (auto v = r.find("obstacle_color")) c.obstacle_color = read_color(*v);
    if (auto v = r.find("exposure")) c.exposure = v->number(above(0.0));
    return c;
}

DyeLayer read_layer(const Reader& r, const std::vector<DyeLayer>& earlier) {
    r.expect_object({"name", "color", "diffusion"});
    DyeLayer layer;
    const Reader name = r.required("name");
    const std::string allowed = "a non-empty string unique among the layers";
    layer.name = name.string(allowed);
    if (layer.name.empty()) name.fail("the name is empty", allowed);
    for (std::size_t k = 0; k < earlier.size(); ++k) {
        if (earlier[k].name == layer.name)
            name.fail(show(name.node()) + " is already the name of grid.layers[" + std::to_string(k) + "]",
                      allowed);
    }
    if (auto v = r.find("color")) layer.color = read_color(*v);
    if (auto v = r.find("diffusion")) layer.diffusion = v->number(at_least(0.0));
    return layer;
}

Obstacle read_obstacle(const Reader& r) {
    // Any shape's keys first (so a non-object fails here), then the shape's own.
    r.expect_object({"type", "min", "max", "center", "radius"});
    const Reader type = r.required("type");
    const std::string shape = type.string("\"box\" or \"circle\"");
    Obstacle o;
    if (shape == "box") {
        r.expect_object({"type", "min", "max"});
        const Reader min = r.required("min"), max = r.required("max");
        o.shape = Obstacle::Shape::Box;
        o.min = read_vec2(min, "[x, y] in m");
        o.max = read_vec2(max, "[x, y] in m");
        if (!(o.max.x > o.min.x && o.max.y > o.min.y)) {
            max.fail(show(max.node()) + " is not above min " + show(min.node()) + " in both x and y",
                     "max[0] > min[0] and max[1] > min[1]");
        }
    } else if (shape == "circle") {
        r.expect_object({"type", "center", "radius"});
        o.shape = Obstacle::Shape::Circle;
        o.center = read_vec2(r.required("center"), "[x, y] in m");
        o.radius = r.required("radius").number(above(0.0));
    } else {
        type.fail(show(type.node()) + " is not a known shape", "\"box\" or \"circle\"");
    }
    return o;
}

// A layer named or indexed; -1 when absent.
int read_layer_ref(const std::optional<Reader>& r, const std::vector<DyeLayer>& layers) {
    if (!r) return -1;
    const int n = int(layers.size());
    std::string names;
    for (const DyeLayer& l : layers) names += (names.empty() ? "" : ", ") + l.name;
    const std::string allowed = layers.empty() ? "a layer defined in grid.layers (none are defined)"
                                               : "a layer name (" + names + ") or an index in [0, " +
                                                     std::to_string(n - 1) + "]";
    if (!r->node().is_string()) return r->integer(0, n - 1, allowed);
    for (int k = 0; k < n; ++k) {
        if (layers[k].name == r->node().get<std::string>()) return k;
    }
    r->fail("unknown layer " + show(r->node()), allowed);
}

// Dye with nowhere to go is a mistake, not a silent no-op.
void check_dye_has_layer(const Reader& source, std::string_view key, float amount, int layer) {
    if (amount > 0.0f && layer < 0) {
        const Reader value = source.required(key);
        value.fail(show(value.node()) + " adds dye but no \"layer\" is given",
                   "0 without a \"layer\", or any value >= 0 with one");
    }
}

Emitter read_emitter(const Reader& r, const GridConfig& g) {
    r.expect_object({"position", "radius", "layer", "rate", "force", "start", "stop"});
    Emitter e;
    e.position = read_position(r.required("position"), g);
    e.radius = r.required("radius").number(above(0.0));
    e.layer = read_layer_ref(r.find("layer"), g.layers);
    if (auto v = r.find("rate")) e.rate = v->number(at_least(0.0));
    if (auto v = r.find("force")) e.force = read_vec2(*v, "[fx, fy] in m/s^2");
    if (auto v = r.find("start")) e.start = v->number(at_least(0.0));
    if (auto v = r.find("stop")) e.stop = v->number(above(e.start));
    check_dye_has_layer(r, "rate", e.rate, e.layer);
    return e;
}

Splat read_splat(const Reader& r, const GridConfig& g) {
    r.expect_object({"time", "position", "radius", "layer", "amount", "velocity"});
    Splat s;
    if (auto v = r.find("time")) s.time = v->number(at_least(0.0));
    s.position = read_position(r.required("position"), g);
    s.radius = r.required("radius").number(above(0.0));
    s.layer = read_layer_ref(r.find("layer"), g.layers);
    if (auto v = r.find("amount")) s.amount = v->number(at_least(0.0));
    if (auto v = r.find("velocity")) s.velocity = read_vec2(*v, "[vx, vy] in m/s");
    check_dye_has_layer(r, "amount", s.amount, s.layer);
    return s;
}

Solver read_solver(const Reader& r) {
    const std::string allowed = "\"jacobi\" or \"rbgs\"";
    const std::string name = r.string(allowed);
    if (name == "jacobi") return Solver::Jacobi;
    if (name == "rbgs") return Solver::RedBlackGaussSeidel;
    r.fail(show(r.node()) + " is not a known solver", allowed);
}

GridConfig read_grid(const Reader& r) {
    r.expect_object({"size", "cell_size", "viscosity", "solver", "diffusion_iterations",
                     "pressure_iterations", "pressure_warm_start", "layers", "obstacles", "emitters", "splats"});
    GridConfig g;
    std::tie(g.width, g.height) = read_size(r.required("size"), 2, kMaxGridSide, "[W, H] in cells");
    if (auto v = r.find("cell_size")) g.cell_size = v->number(above(0.0));
    if (auto v = r.find("viscosity")) g.viscosity = v->number(at_least(0.0));
    if (auto v = r.find("solver")) g.solver = read_solver(*v);
    if (auto v = r.find("diffusion_iterations")) g.diffusion_iterations = v->integer(1, 10000);
    if (auto v = r.find("pressure_iterations")) g.pressure_iterations = v->integer(1, 10000);
    if (auto v = r.find("pressure_warm_start")) g.pressure_warm_start = v->boolean();
    const std::size_t no_limit = std::numeric_limits<std::size_t>::max();
    if (auto v = r.find("layers")) {
        const std::string allowed =
            "an array of at most " + std::to_string(kMaxDyeLayers) + " layer objects";
        for (const Reader& item : v->items(kMaxDyeLayers, allowed))
            g.layers.push_back(read_layer(item, g.layers));
    }
    if (auto v = r.find("obstacles")) {
        for (const Reader& item : v->items(no_limit, "an array of obstacle objects"))
            g.obstacles.push_back(read_obstacle(item));
    }
    if (auto v = r.find("emitters")) {
        for (const Reader& item : v->items(no_limit, "an array of emitter objects"))
            g.emitters.push_back(read_emitter(item, g));
    }
    if (auto v = r.find("splats")) {
        for (const Reader& item : v->items(no_limit, "an array of splat objects"))
            g.splats.push_back(read_splat(item, g));
    }
    return g;
}

// ---- Particles ---------------------------------------------------------------

// The domain [0, w] x [0, h]: required without a grid, else the grid's extent.
glm::vec2 read_domain(const Reader& r, const std::optional<GridConfig>& grid) {
    const std::string shape = "[w, h] in m, each " + above(0.0).describe("a number");
    const std::optional<Reader> v = r.find("domain");
    if (!grid) {
        const auto wh = r.required("domain").tuple(2, shape + " (required when there is no grid)");
        return {wh[0].number(above(0.0)), wh[1].number(above(0.0))};
    }
    const glm::vec2 grid_extent = extent(*grid);
    if (!v) return grid_extent;
    const std::string allowed = "the grid's extent " + show_vec2(grid_extent) +
                                " (W*h x H*h, within 1e-6 relative), or leave domain out";
    const auto wh = v->tuple(2, allowed);
    const glm::vec2 d{wh[0].number(above(0.0)), wh[1].number(above(0.0))};
    for (int k = 0; k < 2; ++k) {
        if (std::abs(double(d[k]) - double(grid_extent[k])) > 1e-6 * double(grid_extent[k]))
            v->fail(show(v->node()) + " is not the grid's extent", allowed);
    }
    return grid_extent;
}

// A rectangle's min and max corners, both required; max above min in x and y.
std::pair<glm::vec2, glm::vec2> read_rect(const Reader& r, glm::vec2 size, bool inside) {
    const Reader min = r.required("min"), max = r.required("max");
    std::pair<glm::vec2, glm::vec2> out;
    if (inside) {
        out = {read_inside(min, size), read_inside(max, size)};
    } else {
        out = {read_vec2(min, "[x, y] in m"), read_vec2(max, "[x, y] in m")};
    }
    const auto [lo, hi] = out;
    if (!(hi.x > lo.x && hi.y > lo.y))
        max.fail(show(max.node()) + " is not above min " + show(min.node()) + " in both x and y",
                 "max[0] > min[0] and max[1] > min[1]");
    return out;
}

FluidType read_fluid(const Reader& r, const std::vector<FluidType>& earlier, float default_viscosity) {
    r.expect_object({"name", "color", "rest_density", "stiffness", "viscosity", "surface_tension",
                     "interface_color"});
    FluidType f;
    f.viscosity = default_viscosity;
    const Reader name = r.required("name");
    const std::string allowed = "a non-empty string unique among the fluids";
    f.name = name.string(allowed);
    if (f.name.empty()) name.fail("the name is empty", allowed);
    for (std::size_t k = 0; k < earlier.size(); ++k) {
        if (earlier[k].name == f.name)
            name.fail(show(name.node()) + " is already the name of particles.fluids[" + std::to_string(k) + "]",
                      allowed);
    }
    if (auto v = r.find("color")) f.color = read_color(*v);
    if (auto v = r.find("rest_density")) f.rest_density = v->number(above(0.0));
    if (auto v = r.find("stiffness")) f.stiffness = v->number(above(0.0));
    if (auto v = r.find("viscosity")) f.viscosity = v->number(at_least(0.0));
    if (auto v = r.find("surface_tension")) f.surface_tension = v->number(at_least(0.0));
    f.interface_color = float(earlier.size());
    if (auto v = r.find("interface_color")) f.interface_color = v->number(kAnyNumber);
    return f;
}

// A fluid named or indexed; the first fluid when absent.
int read_fluid_ref(const std::optional<Reader>& r, const std::vector<FluidType>& fluids) {
    if (!r) return 0;
    const int n = int(fluids.size());
    std::string names;
    for (const FluidType& f : fluids) names += (names.empty() ? "" : ", ") + f.name;
    const std::string allowed =
        "a fluid name (" + names + ") or an index in [0, " + std::to_string(n - 1) + "]";
    if (!r->node().is_string()) return r->integer(0, n - 1, allowed);
    for (int k = 0; k < n; ++k) {
        if (fluids[k].name == r->node().get<std::string>()) return k;
    }
    r->fail("unknown fluid " + show(r->node()), allowed);
}

Block read_block(const Reader& r, const ParticleConfig& p) {
    r.expect_object({"min", "max", "fluid", "velocity"});
    Block b;
    std::tie(b.min, b.max) = read_rect(r, p.domain, true);
    b.fluid = read_fluid_ref(r.find("fluid"), p.fluids);
    if (auto v = r.find("velocity")) b.velocity = read_vec2(*v, "[vx, vy] in m/s");
    return b;
}

Hose read_hose(const Reader& r, const ParticleConfig& p) {
    r.expect_object({"position", "direction", "speed", "rate", "width", "fluid", "start", "stop"});
    Hose h;
    h.position = read_inside(r.required("position"), p.domain);
    if (auto v = r.find("direction")) {
        const std::string allowed = "[dx, dy], a non-zero vector (it is normalised)";
        const glm::vec2 d = read_vec2(*v, allowed);
        const double length = std::hypot(double(d.x), double(d.y));
        if (!(length > 0.0)) v->fail(show(v->node()) + " has no direction", allowed);
        h.direction = glm::vec2(float(d.x / length), float(d.y / length));
    }
    if (auto v = r.find("speed")) h.speed = v->number(at_least(0.0));
    if (auto v = r.find("rate")) h.rate = v->number(above(0.0));
    if (auto v = r.find("width")) h.width = v->number(above(0.0));
    h.fluid = read_fluid_ref(r.find("fluid"), p.fluids);
    if (auto v = r.find("start")) h.start = v->number(at_least(0.0));
    if (auto v = r.find("stop")) h.stop = v->number(above(h.start));
    return h;
}

Burst read_burst(const Reader& r, const ParticleConfig& p) {
    r.expect_object({"time", "position", "radius", "count", "speed", "velocity", "fluid"});
    Burst b;
    if (auto v = r.find("time")) b.time = v->number(at_least(0.0));
    b.position = read_inside(r.required("position"), p.domain);
    if (auto v = r.find("radius")) b.radius = v->number(above(0.0));
    if (auto v = r.find("count")) b.count = v->integer(1, 1000000);
    if (auto v = r.find("speed")) b.speed = v->number(at_least(0.0));
    if (auto v = r.find("velocity")) b.velocity = read_vec2(*v, "[vx, vy] in m/s");
    b.fluid = read_fluid_ref(r.find("fluid"), p.fluids);
    return b;
}

KillZone read_kill_zone(const Reader& r, const ParticleConfig& p) {
    r.expect_object({"min", "max"});
    KillZone z;
    std::tie(z.min, z.max) = read_rect(r, p.domain, false);
    // A zone wholly outside the domain could never remove anything: a mistake, not a no-op.
    if (!(z.min.x < p.domain.x && z.min.y < p.domain.y && z.max.x > 0.0f && z.max.y > 0.0f)) {
        r.fail("min " + show(r.required("min").node()) + " and max " + show(r.required("max").node()) +
                   " do not overlap the domain " + domain_text(p.domain),
               "a box that overlaps the domain " + domain_text(p.domain));
    }
    return z;
}

EquationOfState read_eos(const Reader& r) {
    const std::string allowed = "\"linear\", \"clamped\" or \"tait\"";
    const std::string name = r.string(allowed);
    if (name == "linear") return EquationOfState::Linear;
    if (name == "clamped") return EquationOfState::Clamped;
    if (name == "tait") return EquationOfState::Tait;
    r.fail(show(r.node()) + " is not a known equation of state", allowed);
}

// Lattice points along an edge of `length` at `spacing`: ceil(length / spacing), where a
// ratio within 1e-3 of a whole number counts as that number (0.3 / 0.015 is 20, not 21).
double lattice_points(double length, double spacing) {
    const double ratio = length / spacing;
    const double nearest = std::round(ratio);
    return std::max(1.0, std::abs(ratio - nearest) <= 1e-3 ? nearest : std::ceil(ratio));
}

// dfsph and pbf are in the engine (engine/sph/solvers.cpp) but not yet checked against a
// reference: not selectable from a scene until they are.
ParticleSolver read_particle_solver(const Reader& r) {
    const std::string allowed = "\"muller\" or \"wcsph\"";
    const std::string name = r.string(allowed);
    if (name == "muller") return ParticleSolver::Muller;
    if (name == "wcsph") return ParticleSolver::Wcsph;
    r.fail(show(r.node()) + " is not a known particle solver", allowed);
}

ParticleConfig read_particles(const Reader& r, const std::optional<GridConfig>& grid) {
    r.expect_object({"domain", "h", "spacing", "capacity", "eos", "gravity", "interface_tension",
                     "restitution", "friction", "substeps", "cfl", "energy_margin", "speed_margin", "solver",
                     "sound_speed", "artificial_viscosity", "fluids", "obstacles", "blocks", "hoses", "bursts",
                     "kill_zones"});
    ParticleConfig p;
    // The solver first: it sets the defaults of friction and of the fluids' viscosity.
    if (auto v = r.find("solver")) p.solver = read_particle_solver(*v);
    const bool muller = p.solver == ParticleSolver::Muller;
    if (!muller) p.friction = 0.0f;   // free slip
    p.domain = read_domain(r, grid);
    const double h_max = double(std::min(p.domain.x, p.domain.y)) / 4.0;
    const Bounds h_bounds{0.0, h_max, true, false};
    if (auto v = r.find("h")) {
        p.h = v->number(h_bounds);
    } else if (!h_bounds.contains(p.h)) {
        r.required("h").fail("the default " + format_number(p.h) + " is too large for the domain " +
                                 show_vec2(p.domain),
                             h_bounds.describe("a number") + " (min(domain) / 4)");
    }
    if (auto v = r.find("spacing")) p.spacing = v->number(Bounds{0.0, double(p.h), true, false});
    if (auto v = r.find("capacity")) p.capacity = v->integer(1, 4194304);
    if (auto v = r.find("eos")) p.eos = read_eos(*v);
    if (auto v = r.find("gravity")) p.gravity = read_vec2(*v, "[gx, gy] in m/s^2");
    if (auto v = r.find("interface_tension")) p.interface_tension = v->number(at_least(0.0));
    if (auto v = r.find("restitution")) p.restitution = v->number(kUnit);
    if (auto v = r.find("friction")) p.friction = v->number(kUnit);
    if (auto v = r.find("substeps")) p.substeps = v->integer(0, 1000);
    if (auto v = r.find("cfl")) p.cfl = v->number(Bounds{0.0, 2.0, true, false});
    // The energy and speed monitor (docs/stability.md); 0 turns a rule off.
    if (auto v = r.find("energy_margin")) {
        p.energy_margin = v->number(Bounds{0.0, 100.0, false, false});
        if (p.energy_margin > 0.0f && p.energy_margin < 1.0f)
            v->fail(show(v->node()) + " is below 1: a run could not even keep the energy it started with",
                    "0 (off) or a number in [1, 100]");
    }
    if (auto v = r.find("speed_margin")) p.speed_margin = v->number(Bounds{0.0, 1000.0, false, false});
    if (auto v = r.find("sound_speed")) p.sound_speed = v->number(Bounds{0.0, 10000.0, false, false});
    if (auto v = r.find("artificial_viscosity")) p.artificial_viscosity = v->number(kUnit);

    const std::string fluids_allowed =
        "an array of 1 to " + std::to_string(kMaxFluidTypes) + " fluid objects";
    const Reader fluids = r.required("fluids");
    for (const Reader& item : fluids.items(kMaxFluidTypes, fluids_allowed))
        p.fluids.push_back(read_fluid(item, p.fluids, muller ? 1.0f : 0.0f));
    if (p.fluids.empty()) fluids.fail("no fluids are defined", fluids_allowed);

    const std::size_t no_limit = std::numeric_limits<std::size_t>::max();
    if (auto v = r.find("obstacles")) {
        for (const Reader& item : v->items(no_limit, "an array of obstacle objects"))
            p.obstacles.push_back(read_obstacle(item));
    }
    if (auto v = r.find("blocks")) {
        for (const Reader& item : v->items(no_limit, "an array of block objects"))
            p.blocks.push_back(read_block(item, p));
        const double s = p.lattice();
        double count = 0.0;
        for (const Block& b : p.blocks)
            count += lattice_points(double(b.max.x) - b.min.x, s) * lattice_points(double(b.max.y) - b.min.y, s);
        if (count > double(p.capacity)) {
            v->fail("the blocks place " + format_number(count) + " particles at spacing " +
                        format_number(s) + " m, more than capacity " + std::to_string(p.capacity),
                    "at most capacity (" + std::to_string(p.capacity) +
                        ") particles in all blocks together: raise capacity or spacing, or shrink the blocks");
        }
    }
    if (auto v = r.find("hoses")) {
        for (const Reader& item : v->items(no_limit, "an array of hose objects"))
            p.hoses.push_back(read_hose(item, p));
    }
    if (auto v = r.find("bursts")) {
        for (const Reader& item : v->items(no_limit, "an array of burst objects"))
            p.bursts.push_back(read_burst(item, p));
    }
    if (auto v = r.find("kill_zones")) {
        for (const Reader& item : v->items(no_limit, "an array of kill zone objects"))
            p.kill_zones.push_back(read_kill_zone(item, p));
    }
    return p;
}

SceneConfig read_scene(const Reader& r) {
    r.expect_object({"name", "seed", "time", "render", "grid", "particles"});
    SceneConfig s;
    if (auto v = r.find("name")) s.name = v->string("a string");
    if (auto v = r.find("seed")) s.seed = v->uint64();
    if (auto v = r.find("time")) s.time = read_time(*v);
    if (auto v = r.find("render")) s.render = read_render(*v);
    if (auto v = r.find("grid")) s.grid = read_grid(*v);
    if (auto v = r.find("particles")) s.particles = read_particles(*v, s.grid);
    if (!s.grid && !s.particles)
        r.fail("the scene has neither \"grid\" nor \"particles\"",
               "an object with a \"grid\" object, a \"particles\" object, or both");
    return s;
}

// ---- Malformed JSON ----------------------------------------------------------

// Re-reads text that failed to parse, to say where. nlohmann's DOM parser reports
// a number overflow (1e999) without a position, so this SAX pass records the byte
// offset and the key path of the value being read when the parser gives up.
class ErrorLocator final : public json::json_sax_t {
public:
    std::size_t bytes_read = 0;
    std::string token, message, path;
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

    bool parse_error(std::size_t position, const std::string& last_token,
                     const json::exception& e) override {
        bytes_read = position;
        token = last_token;
        id = e.id;
        // "[json.exception.parse_error.101] parse error at line 1, column 7: <message>"
        const std::string_view what = e.what();
        const std::size_t colon = what.find(": ");
        message = colon == std::string_view::npos ? what : what.substr(colon + 2);
        for (const Level& level : levels_)
            path = level.array ? index_path(path, level.index) : child_path(path, level.key);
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
        levels_.pop_back();
        return value();
    }
    // A complete value was read: the enclosing array moves to its next element.
    bool value() {
        if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
        return true;
    }
    std::vector<Level> levels_;
};

// "line L, column C" (1-based, columns in bytes) of the last byte the parser read.
std::string line_column(std::string_view text, std::size_t bytes_read) {
    const std::size_t at = std::min(bytes_read > 0 ? bytes_read - 1 : 0, text.size());
    const std::string_view before = text.substr(0, at);
    const auto line = 1 + std::count(before.begin(), before.end(), '\n');
    const std::size_t newline = before.rfind('\n');
    const std::size_t column = at - (newline == std::string_view::npos ? 0 : newline + 1) + 1;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string malformed_json_error(std::string_view text, std::string_view source) {
    ErrorLocator where;
    json::sax_parse(text.begin(), text.end(), &where);
    constexpr int kNumberOverflow = 406;  // out_of_range.406: a number beyond double's range
    if (where.id == kNumberOverflow)
        return error(source, where.path, where.token + " is not a finite number",
                     "a finite number (magnitude below 1.8e308)");
    return std::string(source) + ": " + line_column(text, where.bytes_read) + ": " + where.message +
           "; allowed: valid JSON (RFC 8259)";
}

// ---- The built-in scene ------------------------------------------------------

Obstacle box(glm::vec2 min, glm::vec2 max) {
    Obstacle o;
    o.shape = Obstacle::Shape::Box;
    o.min = min;
    o.max = max;
    return o;
}

Obstacle circle(glm::vec2 center, float radius) {
    Obstacle o;
    o.shape = Obstacle::Shape::Circle;
    o.center = center;
    o.radius = radius;
    return o;
}

}  // namespace

Result<SceneConfig> parse_scene(std::string_view json_text, std::string_view source) {
    try {
        json doc;
        try {
            doc = json::parse(json_text.begin(), json_text.end());
        } catch (const json::exception&) {
            return Result<SceneConfig>::failure(ErrorKind::BadScene, malformed_json_error(json_text, source));
        }
        return read_scene(Reader(doc, "", source));
    } catch (const ParseError& e) {
        return Result<SceneConfig>::failure(ErrorKind::BadScene, e.message);
    } catch (const std::exception& e) {  // e.g. std::bad_alloc: still an error value
        return Result<SceneConfig>::failure(ErrorKind::BadScene, error(source, "", e.what(), "a scene this machine can load"));
    }
}

Result<SceneConfig> load_scene(const std::filesystem::path& path) {
    const std::string source = path.string();
    const auto cannot_read = [&](int err) {
        return Result<SceneConfig>::failure(ErrorKind::Io, source + ": cannot read the file (" + std::strerror(err) +
                                            "); allowed: a readable JSON scene file");
    };
    errno = 0;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(source.c_str(), "rb"),
                                                               &std::fclose);
    if (!file) return cannot_read(errno);
    std::string text;
    char buffer[4096];
    while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get()))
        text.append(buffer, n);
    if (std::ferror(file.get())) return cannot_read(errno);  // e.g. EISDIR for a directory
    return parse_scene(text, source);
}

SceneConfig default_scene() {
    SceneConfig s;
    s.name = "default";
    s.seed = 1;
    s.time = {1.0f / 60.0f, 1, 240};
    s.render.width = 512;
    s.render.height = 512;

    GridConfig& g = s.grid.emplace();
    g.width = 256;
    g.height = 256;  // 1 m x 1 m, h = 1/256 m
    g.viscosity = 1e-5f;
    g.solver = Solver::Jacobi;
    g.diffusion_iterations = 20;
    g.pressure_iterations = 30;
    g.pressure_warm_start = true;   // 30 warm iterations beat 60 cold ones (docs/benchmarks.md)
    g.layers = {
        {"water", {0.10f, 0.45f, 0.95f}, 2e-6f},
        {"oil", {0.95f, 0.45f, 0.05f}, 1e-6f},
        {"honey", {1.00f, 0.80f, 0.20f}, 1e-6f},
        {"ink", {0.85f, 0.15f, 0.70f}, 5e-6f},
    };
    g.obstacles = {
        circle({0.50f, 0.50f}, 0.08f),
        box({0.22f, 0.64f}, {0.38f, 0.68f}),
        box({0.62f, 0.30f}, {0.78f, 0.34f}),
        circle({0.30f, 0.32f}, 0.04f),
    };
    g.emitters = {
        // position, radius, layer, rate, force, start[, stop]
        {{0.05f, 0.40f}, 0.04f, 0, 2.0f, {4.0f, 0.8f}, 0.0f},          // water from the left
        {{0.95f, 0.60f}, 0.04f, 1, 2.0f, {-4.0f, -0.8f}, 0.0f},        // oil from the right
        {{0.55f, 0.05f}, 0.05f, 2, 1.5f, {-0.5f, 3.0f}, 0.0f, 3.0f},   // honey from below, 3 s
        {{0.85f, 0.06f}, 0.03f, 3, 2.5f, {-2.0f, 2.5f}, 1.0f},         // ink from the corner, after 1 s
    };
    g.splats = {
        // time, position, radius, layer, amount, velocity
        {0.5f, {0.50f, 0.85f}, 0.05f, 3, 1.0f, {0.0f, -1.0f}},
        {1.5f, {0.20f, 0.80f}, 0.04f, 0, 1.0f, {1.0f, 0.0f}},
        {2.5f, {0.80f, 0.80f}, 0.04f, 1, 1.0f, {-1.0f, -0.5f}},
    };
    return s;
}

std::vector<std::string> scene_warnings(const SceneConfig& scene) {
    std::vector<std::string> out;
    if (!scene.particles) return out;
    const ParticleConfig& p = *scene.particles;
    for (std::size_t k = 0; k < p.fluids.size() && p.solver == ParticleSolver::Muller; ++k) {
        const FluidType& f = p.fluids[k];
        const double minimum = 0.005 * double(f.rest_density) * double(p.h) * std::sqrt(double(f.stiffness));
        if (double(f.viscosity) >= minimum) continue;
        char text[400];
        std::snprintf(text, sizeof(text),
                      "particles.fluids[%zu].viscosity: %g is below %.3g = 0.005 rest_density h sqrt(stiffness); "
                      "the pressure noise is not damped and the fluid may boil at rest (docs/stability.md)",
                      k, double(f.viscosity), minimum);
        out.push_back(scene.name + ": " + text);
    }
    // Hoses faster than their lattice holds: rows closer than the spacing crowd the nozzle and
    // explode into spray (docs/stability.md "Emitters").
    for (const HoseClamp& c : hose_clamps(p)) {
        char text[400];
        std::snprintf(text, sizeof(text),
                      "particles.hoses[%zu].rate: %g particles/s is more than its lattice holds; the rate that fits is "
                      "%.4g (speed x particles across / spacing%s); %s",
                      c.hose, double(c.requested), double(c.allowed),
                      p.solver == ParticleSolver::Wcsph ? " x 0.8 for wcsph" : "",
                      c.clamped ? "the engine emits at that rate"
                                : "muller emits as asked, which may blow up into spray");
        out.push_back(scene.name + ": " + text);
    }
    return out;
}

}  // namespace slosh
