#include "frame/arena.hpp"

#include <algorithm>

namespace slosh::frame {

namespace {
constexpr std::size_t kAlign = 16;
constexpr std::size_t kMinBytes = 4096;
std::size_t aligned(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }
}  // namespace

Span HostArena::allocate(std::size_t bytes) {
    const std::size_t need = aligned(std::max<std::size_t>(bytes, 1));
    if (!current_ || used_ + need > current_->size()) {
        if (current_) outgrown_.push_back(std::move(current_));
        current_ = std::make_unique<gpu::Buffer>(*ctx_, std::max({kMinBytes, 2 * (peak_ + need), 2 * need}), memory_);
        used_ = 0;
    }
    gpu::Buffer& b = *current_;
    Span s{static_cast<std::byte*>(b.mapped()) + used_, b.address() + used_, &b, used_, bytes};
    used_ += need;
    std::size_t outgrown = 0;
    for (const auto& o : outgrown_) outgrown += o->size();
    peak_ = std::max(peak_, used_ + outgrown);
    return s;
}

void HostArena::reset() {
    outgrown_.clear();
    used_ = 0;
    // Outgrown mid-frame: one buffer that holds the whole peak next time.
    if (current_ && peak_ > current_->size()) current_ = std::make_unique<gpu::Buffer>(*ctx_, 2 * peak_, memory_);
}

void HostArena::invalidate() const {
    if (current_) current_->invalidate();
    for (const auto& b : outgrown_) b->invalidate();
}

}  // namespace slosh::frame
