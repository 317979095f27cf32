// Player configuration: curves and the range checks (docs/player.md "Configuration").
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "interact/format.hpp"
#include "interact/geometry.hpp"
#include "slosh/player.hpp"

namespace slosh {

double evaluate(const Curve& curve, double fullness) {
    if (curve.empty()) return 1.0;
    if (fullness <= curve.front().fullness) return curve.front().factor;
    for (std::size_t i = 1; i < curve.size(); ++i) {
        const CurvePoint& a = curve[i - 1];
        const CurvePoint& b = curve[i];
        if (fullness <= b.fullness) {
            const double t = (fullness - a.fullness) / (b.fullness - a.fullness);
            return (1.0 - t) * a.factor + t * b.factor;   // exactly a or b at the ends
        }
    }
    return curve.back().factor;
}

namespace {

using interact::format_number;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A closed or half-open interval [lo, hi], (lo, hi], ...
struct Range {
    double lo, hi;
    bool lo_open = false, hi_open = false;
    bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
    std::string describe(const char* noun = "a number") const {
        return std::string(noun) + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
               (hi_open ? ")" : "]");
    }
};

std::string message(const std::string& key, const std::string& what, const std::string& allowed) {
    return "player." + key + ": " + what + "; allowed: " + allowed;
}

// The first failure of a list of checks.
class Checks {
public:
    void number(const std::string& key, double v, Range r) {
        if (!error_ && !r.contains(v)) error_ = message(key, format_number(v) + " is out of range", r.describe());
    }
    void integer(const std::string& key, int v, int lo, int hi) {
        if (!error_ && (v < lo || v > hi))
            error_ = message(key, std::to_string(v) + " is out of range",
                             Range{double(lo), double(hi)}.describe("an integer"));
    }
    enum class Direction { NonIncreasing, NonDecreasing };
    void curve(const std::string& key, const Curve& c, Range factors, Direction dir) {
        if (error_) return;
        const char* shape = dir == Direction::NonIncreasing ? "non-increasing" : "non-decreasing";
        const std::string allowed = std::string("1 to 32 points, fullness strictly increasing in [0, 1], ") + shape +
                                    " factors " + factors.describe("each");
        if (c.empty() || c.size() > 32) {
            error_ = message(key, std::to_string(c.size()) + " points", allowed);
            return;
        }
        for (std::size_t i = 0; i < c.size() && !error_; ++i) {
            const std::string at = key + "[" + std::to_string(i) + "]";
            number(at + ".fullness", c[i].fullness, {0.0, 1.0});
            number(at + ".factor", c[i].factor, factors);
            if (error_ || i == 0) continue;
            if (!(c[i].fullness > c[i - 1].fullness))
                error_ = message(at + ".fullness",
                                 format_number(c[i].fullness) + " is not after the previous point's " +
                                     format_number(c[i - 1].fullness),
                                 allowed);
            else if (dir == Direction::NonIncreasing ? c[i].factor > c[i - 1].factor : c[i].factor < c[i - 1].factor)
                error_ = message(at + ".factor",
                                 format_number(c[i].factor) +
                                     (dir == Direction::NonIncreasing ? " rises from" : " falls from") +
                                     " the previous point's " + format_number(c[i - 1].factor),
                                 allowed);
        }
    }
    void fail(const std::string& key, const std::string& what, const std::string& allowed) {
        if (!error_) error_ = message(key, what, allowed);
    }
    std::optional<std::string> result() const { return error_; }
    bool failed() const { return error_.has_value(); }

private:
    std::optional<std::string> error_;
};

std::string show(glm::dvec2 v) {
    std::string text(1, '[');  // appended, not "[" + ...: GCC 12's false -Wrestrict (bug 105329)
    text += format_number(v.x);
    text += ", ";
    text += format_number(v.y);
    text += ']';
    return text;
}

}  // namespace

std::optional<std::string> check(const PlayerConfig& c) {
    Checks k;
    k.number("width", c.width, {0.0, 10.0, true});
    k.number("height", c.height, {0.0, 10.0, true});
    k.number("crouch_height", c.crouch_height, {0.0, c.height, true});
    k.number("start[0]", c.start.x, {-1e9, 1e9});
    k.number("start[1]", c.start.y, {-1e9, 1e9});
    k.number("gravity", c.gravity, {0.0, 100.0});
    k.number("max_walk_speed", c.max_walk_speed, {0.0, 20.0});
    k.number("walk_acceleration", c.walk_acceleration, {0.0, 1000.0});
    k.number("ground_friction", c.ground_friction, {0.0, 10.0});
    k.number("air_control", c.air_control, {0.0, 1.0});
    k.number("crouch_speed", c.crouch_speed, {0.0, 1.0});
    k.number("jump_velocity", c.jump_velocity, {0.0, 20.0});
    k.number("max_fall_speed", c.max_fall_speed, {0.0, 50.0, true});
    k.number("max_slope_deg", c.max_slope_deg, {0.0, 89.0});
    k.curve("jump_curve", c.jump_curve, {0.0, 10.0}, Checks::Direction::NonIncreasing);
    k.curve("friction_curve", c.friction_curve, {0.0, 10.0}, Checks::Direction::NonIncreasing);
    k.curve("wetness_curve", c.wetness_curve, {0.0, 1.0}, Checks::Direction::NonDecreasing);
    k.number("capacity", c.capacity, {0.0, 1e9, true});
    k.number("dry_mass", c.dry_mass, {0.0, 1e9, true});
    k.number("absorb_rate", c.absorb_rate, {0.0, 1e9});
    k.number("release_rate", c.release_rate, {0.0, 1e9});
    k.number("min_mass_fraction", c.min_mass_fraction, {0.0, 1.0, true, true});
    k.number("release_speed", c.release_speed, {0.0, 10.0});
    k.number("release_min_gap", c.release_min_gap, {0.5, 1.0});
    k.integer("release_memory_frames", c.release_memory_frames, 1, 600);
    k.number("dye_unit_mass", c.dye_unit_mass, {0.0, 1e9, true});
    std::set<int> seen;
    for (std::size_t i = 0; i < c.dye_layers.size() && !k.failed(); ++i) {
        const std::string key = "dye_layers[" + std::to_string(i) + "]";
        k.integer(key, c.dye_layers[i], 0, kMaxDyeLayers - 1);
        if (!seen.insert(c.dye_layers[i]).second) k.fail(key, std::to_string(c.dye_layers[i]) + " is listed twice", "each layer once");
    }
    return k.result();
}

std::optional<std::string> check(const PlayerConfig& c, const Level& level, const FluidSetup& fluids) {
    if (auto e = check(c)) return e;
    Checks k;
    if (!(level.domain.x > 0.0 && level.domain.y > 0.0 && std::isfinite(level.domain.x) && std::isfinite(level.domain.y)))
        k.fail("(level)", "the domain " + show(level.domain) + " is empty", "a domain with both sides > 0");
    k.number("width", c.width, {0.0, level.domain.x, true});
    k.number("height", c.height, {0.0, level.domain.y, true});
    if (!k.failed() && interact::blocked(interact::box_at(c.start, c.width, c.height), level))
        k.fail("start", show(c.start) + " puts the standing box " + show(c.start - glm::dvec2(0.5 * c.width, 0.0)) +
                            " to " + show(c.start + glm::dvec2(0.5 * c.width, c.height)) + " in a solid or outside the domain",
               "feet where the standing box is inside [0, " + format_number(level.domain.x) + "] x [0, " +
                   format_number(level.domain.y) + "] and clear of every obstacle");
    for (std::size_t i = 0; i < c.dye_layers.size(); ++i) {
        const std::string key = "dye_layers[" + std::to_string(i) + "]";
        if (fluids.dye_layers <= 0) k.fail(key, std::to_string(c.dye_layers[i]) + " is not a dye layer of the scene", "none: the scene has no dye layers");
        else k.integer(key, c.dye_layers[i], 0, fluids.dye_layers - 1);
    }
    // The fluids come from the engine, not from the player's keys: a plain sentence.
    if (!fluids.lattice_mass.empty() && !(fluids.spacing > 0.0 && std::isfinite(fluids.spacing)))
        k.fail("(fluids)", "lattice spacing " + format_number(fluids.spacing), "a spacing > 0 with particle fluids");
    for (std::size_t f = 0; f < fluids.lattice_mass.size(); ++f)
        if (!(fluids.lattice_mass[f] > 0.0 && std::isfinite(fluids.lattice_mass[f])))
            k.fail("(fluids)", "lattice mass " + format_number(fluids.lattice_mass[f]) + " of fluid " + std::to_string(f),
                   "a finite mass > 0");
    if (fluids.dye_layers < 0 || fluids.dye_layers > kMaxDyeLayers)
        k.fail("(fluids)", std::to_string(fluids.dye_layers) + " dye layers", "0 to " + std::to_string(kMaxDyeLayers));
    if (fluids.dye_layers > 0 && !(fluids.cell_size > 0.0 && std::isfinite(fluids.cell_size)))
        k.fail("(fluids)", "cell size " + format_number(fluids.cell_size), "a cell size > 0 with dye layers");
    for (std::size_t i = 0; i < level.spouts.size(); ++i) {
        const Spout& s = level.spouts[i];
        const std::string key = "spouts[" + std::to_string(i) + "]";
        if (s.trigger.empty()) k.fail(key + ".trigger", show(s.trigger.min) + " to " + show(s.trigger.max) + " is empty", "a box with max > min");
        const int count = s.fluid.system == FluidSystem::Particles ? int(fluids.lattice_mass.size()) : fluids.dye_layers;
        if (s.fluid.index < 0 || s.fluid.index >= count)
            k.fail(key + ".fluid", std::to_string(s.fluid.index) + " is not a " +
                                       (s.fluid.system == FluidSystem::Particles ? "particle fluid" : "dye layer") + " of the scene",
                   count > 0 ? "an index in [0, " + std::to_string(count - 1) + "]" : "none: the scene has no such fluid");
    }
    return k.result();
}

}  // namespace slosh
