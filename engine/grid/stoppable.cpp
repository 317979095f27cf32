#include "grid/stoppable.hpp"

#include <algorithm>

namespace slosh::grid {

void StopTable::begin(gpu::Recorder& rec) const {
    if (!buffer_ || registry_->groups.empty()) return;
    rec.update(*buffer_, registry_->groups.data(), std::uint32_t(registry_->groups.size() * 12), offset_);
}

int StopTable::slot(gpu::Recorder& rec, std::array<std::uint32_t, 3> groups) const {
    std::vector<std::array<std::uint32_t, 3>>& known = registry_->groups;
    const auto it = std::find(known.begin(), known.end(), groups);
    if (it != known.end()) return int(it - known.begin());
    if (known.size() >= kSlots) return -1;
    known.push_back(groups);
    const int s = int(known.size() - 1);
    rec.update(*buffer_, groups.data(), 12, offset_ + std::size_t(s) * 12);
    return s;
}

}  // namespace slosh::grid
