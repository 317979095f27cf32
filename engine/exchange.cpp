#include "slosh/exchange.hpp"

namespace slosh {

int attribute_width(Attribute a) {
    switch (a) {
    case Attribute::Position:
    case Attribute::Velocity:
    case Attribute::Acceleration: return 2;
    default: return 1;
    }
}

const char* attribute_name(Attribute a) {
    switch (a) {
    case Attribute::Id: return "id";
    case Attribute::Position: return "position";
    case Attribute::Velocity: return "velocity";
    case Attribute::Acceleration: return "acceleration";
    case Attribute::Mass: return "mass";
    case Attribute::Fluid: return "fluid";
    case Attribute::Density: return "density";
    case Attribute::Pressure: return "pressure";
    }
    return "?";
}

std::size_t ParticleExport::bytes() const {
    std::size_t total = 0;
    for (const auto& w : words_) total += w.size() * 4;
    return total;
}

void ParticleExport::set_column(Attribute a, std::vector<std::uint32_t> words) {
    present_ |= 1u << unsigned(a);
    words_[unsigned(a)] = std::move(words);
}

void ParticleExport::clear() {
    present_ = 0;
    rows = 0;
    truncated = false;
    frame = -1;
    for (auto& w : words_) w.clear();
}

}  // namespace slosh
