#pragma once
// Records a frame's work into one command buffer as a sequence of named passes.
// Every command is followed by one global memory barrier (compute and transfer writes ->
// compute and transfer reads/writes and indirect-command reads): passes form a chain, each
// reading what the previous wrote. A pass opens with a GPU timestamp, so per-pass time is measured.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "gpu/buffer.hpp"
#include "gpu/kernel.hpp"

namespace slosh::gpu {

class Context;

// GPU timestamp queries (RAII).
class TimestampPool {
public:
    TimestampPool(Context& ctx, std::uint32_t capacity);
    ~TimestampPool();
    TimestampPool(const TimestampPool&) = delete;
    TimestampPool& operator=(const TimestampPool&) = delete;
    VkQueryPool handle() const { return pool_; }
    std::uint32_t capacity() const { return capacity_; }
    // Waits for `count` results; returns nanoseconds since the first.
    std::vector<double> read(std::uint32_t count) const;

private:
    Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    std::uint32_t capacity_;
};

struct PassMark {
    std::string_view name;        // a string literal: recording a frame allocates no strings
    int step = 0;                 // step within the frame
    std::uint32_t dispatches = 0;
};

class Recorder {
public:
    // Records into `cmd`; `status` is the frame's StatusHeader (gpu/status.hpp) the passes
    // report into; `timestamps` may be null (no profiling).
    Recorder(VkCommandBuffer cmd, VkDeviceAddress status, TimestampPool* timestamps = nullptr);
    // A dry recorder: records no command at all, only the passes and their dispatch counts
    // (how pass lists are derived from the code that really records them).
    static Recorder dry();

    // Opens a named pass; the tag (its sequence number in this recorder) is what kernels
    // write into the status word when they produce a non-finite value.
    void pass(std::string_view name, int step = 0);   // `name` must outlive the recorder (a literal)
    // The open pass's tag. Every dispatch belongs to a pass: asking with none open is an
    // engine bug (std::logic_error), not a silent "no tag".
    std::uint32_t tag() const;
    VkDeviceAddress status() const { return status_; }
    bool dry_run() const { return cmd_ == VK_NULL_HANDLE; }

    template <class Push>
    void dispatch(const Kernel& k, std::uint32_t threads_x, std::uint32_t threads_y, const Push& push) {
        static_assert(sizeof(Push) <= 128, "push constants are limited to 128 bytes");
        dispatch_raw(k, threads_x, threads_y, &push, sizeof(Push));
    }
    // The group counts (3 words) read from `args` at `offset` when the GPU runs it: work that an
    // earlier dispatch may cancel by writing zeros there (grid/stoppable.hpp).
    template <class Push>
    void dispatch_indirect(const Kernel& k, const Buffer& args, std::size_t offset, const Push& push) {
        static_assert(sizeof(Push) <= 128, "push constants are limited to 128 bytes");
        dispatch_indirect_raw(k, args, offset, &push, sizeof(Push));
    }
    // The storage texel buffers the next dispatches of `k` read and write, binding by binding
    // in the kernel's order and formats (pushed descriptors: they hold until the next call).
    // At most kMaxTexels (Vulkan guarantees 32 pushed descriptors, maxPushDescriptors).
    static constexpr std::size_t kMaxTexels = 16;
    void texels(const Kernel& k, std::initializer_list<const Buffer*> buffers);
    void fill(const Buffer& b, std::uint32_t value);
    void fill(const Buffer& b, std::size_t offset, std::size_t bytes, std::uint32_t value);
    void update(const Buffer& b, const void* data, std::uint32_t bytes, std::size_t offset = 0);   // bytes <= 65536
    void copy(const Buffer& src, const Buffer& dst, std::size_t bytes, std::size_t src_offset = 0,
              std::size_t dst_offset = 0);
    // Makes everything recorded so far visible to host reads after the fence.
    void to_host();
    // Writes the closing timestamp.
    void finish();

    VkCommandBuffer command_buffer() const { return cmd_; }
    const std::vector<PassMark>& passes() const { return passes_; }
    std::uint32_t dispatch_count() const { return dispatches_; }
    std::uint32_t timestamps_written() const { return stamps_; }

private:
    void dispatch_raw(const Kernel& k, std::uint32_t tx, std::uint32_t ty, const void* push, std::uint32_t bytes);
    void dispatch_indirect_raw(const Kernel& k, const Buffer& args, std::size_t offset, const void* push,
                               std::uint32_t bytes);
    void barrier();
    void stamp();
    VkCommandBuffer cmd_;
    VkDeviceAddress status_;
    TimestampPool* timestamps_;
    std::vector<PassMark> passes_;
    std::uint32_t dispatches_ = 0;
    std::uint32_t stamps_ = 0;
};

}  // namespace slosh::gpu
