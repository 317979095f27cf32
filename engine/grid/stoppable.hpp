#pragma once
// The dispatches of a pressure solve under grid.pressure_tolerance, made indirect (docs/kernels.md
// "Residual stop"): their workgroup counts live in a table on the GPU, one slot per distinct
// count, which the residual check (pressure_residual.comp) zeroes when the solve converges, so
// every later dispatch of that solve launches no workgroup at all. Each kernel still reads the
// converged flag and returns, so the table only saves launches: a dispatch whose count has no
// slot (the table full) or is recorded before its slot was first written still does the right
// thing.
#include <array>
#include <cstdint>
#include <vector>

#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"
#include "gpu/recorder.hpp"

namespace slosh::grid {

class StopTable {
public:
    static constexpr std::uint32_t kSlots = 64;
    static constexpr std::size_t kBytes = kSlots * 3 * sizeof(std::uint32_t);   // one table

    // The distinct workgroup counts seen so far, shared by the tables of every projection.
    struct Registry {
        std::vector<std::array<std::uint32_t, 3>> groups;
    };

    StopTable() = default;   // no table: direct dispatches
    StopTable(const gpu::Buffer& buffer, std::size_t offset, Registry& registry)
        : buffer_(&buffer), offset_(offset), registry_(&registry) {}

    explicit operator bool() const { return buffer_ != nullptr; }
    VkDeviceAddress address() const { return buffer_ ? buffer_->address() + offset_ : 0; }

    // At the start of a solve: every known slot's counts written back (the last solve may have
    // zeroed them).
    void begin(gpu::Recorder& rec) const;

    template <class Push>
    void dispatch(gpu::Recorder& rec, const gpu::Kernel& k, std::uint32_t tx, std::uint32_t ty, const Push& push) const {
        if (!buffer_ || tx == 0 || ty == 0) {
            rec.dispatch(k, tx, ty, push);
            return;
        }
        const int s = slot(rec, {(tx + k.local_x() - 1) / k.local_x(), (ty + k.local_y() - 1) / k.local_y(), 1u});
        if (s < 0) rec.dispatch(k, tx, ty, push);
        else rec.dispatch_indirect(k, *buffer_, offset_ + std::size_t(s) * 12, push);
    }

private:
    // The slot of `groups`, registered (and written into this table) when new; -1 when full.
    int slot(gpu::Recorder& rec, std::array<std::uint32_t, 3> groups) const;

    const gpu::Buffer* buffer_ = nullptr;
    std::size_t offset_ = 0;
    Registry* registry_ = nullptr;
};

}  // namespace slosh::grid
