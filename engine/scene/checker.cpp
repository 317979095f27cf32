#include "scene/checker.hpp"

namespace slosh::scene {

const json* Checker::find(std::string_view key) const {
    if (key.empty()) return node_;
    if (!node_ || !node_->is_object()) return nullptr;
    const auto it = node_->find(key);
    return it == node_->end() ? nullptr : &*it;
}

Checker Checker::element(std::size_t i) const {
    const json* e = node_ && node_->is_array() && i < node_->size() ? &(*node_)[i] : nullptr;
    return Checker(e, path_.index(i));
}

std::string Checker::show(std::string_view key, const std::string& fallback) const {
    if (const json* v = find(key)) return scene::show(*v);
    return clip(fallback);
}

void Checker::fail(std::string_view key, std::string what, std::string allowed) const {
    throw SceneError{key.empty() ? path_ : path_.key(key), std::move(what), std::move(allowed)};
}

void Checker::number(std::string_view key, float v, const Bounds& b, Need) const {
    const bool forever = b.infinite_ok && std::isinf(v) && v > 0;
    if (!std::isfinite(v) && !forever) fail(key, show(key, v) + " is not a finite number", b.describe());
    if (!b.contains(v)) fail(key, show(key, v) + " is out of range", b.describe());
}

void Checker::number(std::string_view key, double v, const Bounds& b, Need) const {
    if (!std::isfinite(v)) fail(key, show(key, v) + " is not a finite number", b.describe());
    if (!b.contains(v)) fail(key, show(key, v) + " is out of range", b.describe());
}

void Checker::vec2(std::string_view key, glm::dvec2 v, const std::string&, Need) const {
    const Checker c = child(key);
    for (std::size_t k = 0; k < 2; ++k) c.element(k).number("", v[int(k)], kAnyNumber);
}

void Checker::references(std::string_view key, const std::vector<int>& v, const RefSpec& spec, std::size_t max) const {
    const Checker c = child(key);
    if (v.size() > max)
        c.fail("", std::to_string(v.size()) + " entries are too many",
               "an array of at most " + std::to_string(max) + " of: " + spec.allowed());
    for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i] < 0 || std::size_t(v[i]) >= spec.names.size())
            c.element(i).fail("", c.element(i).show("", std::to_string(v[i])) + " is out of range", spec.allowed());
}

void Checker::integer(std::string_view key, int v, const IntRange& r, Need) const {
    if (v < r.lo || v > r.hi) fail(key, show(key, std::to_string(v)) + " is out of range", r.describe());
}

void Checker::vec2(std::string_view key, glm::vec2 v, const std::string&, Need) const {
    const Checker c = child(key);
    for (std::size_t k = 0; k < 2; ++k) c.element(k).number("", v[int(k)], kAnyNumber);
}

void Checker::point(std::string_view key, glm::vec2 p, glm::vec2 domain, Need) const {
    vec2(key, p, "");
    if (p.x < 0.0f || p.y < 0.0f || p.x > domain.x || p.y > domain.y)
        fail(key, show(key, p) + " is outside the domain", "[x, y] in m, inside the domain " + domain_text(domain));
}

void Checker::color(std::string_view key, glm::vec3 v) const {
    const Checker c = child(key);
    for (std::size_t k = 0; k < 3; ++k) c.element(k).number("", v[int(k)], kUnit);
}

void Checker::size(std::string_view key, int w, int h, const IntRange& r, const std::string&, Need) const {
    const Checker c = child(key);
    c.element(0).integer("", w, r);
    c.element(1).integer("", h, r);
}

void Checker::reference(std::string_view key, int v, const RefSpec& spec) const {
    if (v == -1 && spec.none_ok && !has(key)) return;
    if (v < 0 || std::size_t(v) >= spec.names.size())
        fail(key, show(key, std::to_string(v)) + " is out of range", spec.allowed());
}

}  // namespace slosh::scene
