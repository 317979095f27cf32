#pragma once
// Host-visible memory handed out while one frame is recorded and kept until that frame has
// retired: uploads the frame's commands read (imports, edits) and readback spans they write
// (exports). A buffer outgrown mid-frame is kept too, since commands already recorded refer
// to it; the next frame in the slot starts with one buffer big enough for both.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "gpu/buffer.hpp"

namespace slosh::frame {

struct Span {
    std::byte* host = nullptr;        // mapped memory
    VkDeviceAddress address = 0;      // the same memory as the GPU sees it
    const gpu::Buffer* buffer = nullptr;
    std::size_t offset = 0;           // within *buffer
    std::size_t bytes = 0;
    explicit operator bool() const { return host != nullptr; }
};

class HostArena {
public:
    HostArena(gpu::Context& ctx, gpu::Memory memory) : ctx_(&ctx), memory_(memory) {}

    // `bytes` (> 0) aligned to 16, valid until reset().
    Span allocate(std::size_t bytes);
    // The frame that used the arena has retired: everything handed out is free again.
    void reset();
    // Makes device writes visible to host reads (readback arenas, before harvesting).
    void invalidate() const;
    std::size_t capacity() const { return current_ ? current_->size() : 0; }

private:
    gpu::Context* ctx_;
    gpu::Memory memory_;
    // Behind pointers, so a Span's `buffer` stays the buffer it was cut from when the arena
    // grows.
    std::unique_ptr<gpu::Buffer> current_;
    std::size_t used_ = 0, peak_ = 0;
    std::vector<std::unique_ptr<gpu::Buffer>> outgrown_;
};

}  // namespace slosh::frame
