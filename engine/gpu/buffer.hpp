#pragma once
#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace slosh::gpu {

class Context;

enum class Memory {
    Device,     // device-local: fields, particles
    Readback,   // host-visible, cached, persistently mapped: frames, status words
    Upload,     // host-visible, coherent, persistently mapped: imports written by the host
};

// A storage buffer with its own memory and a device address (kernels reach buffers
// through addresses in push constants, so there are no descriptor sets to churn), which the
// grid's solver sweeps and the particles' neighbour passes also read and write as a storage
// texel buffer of 32-bit texels (texel_view; docs/architecture.md "Kernels on llvmpipe":
// llvmpipe loads a texel about twice as fast as a buffer word).
class Buffer {
public:
    Buffer() = default;
    Buffer(Context& ctx, std::size_t bytes, Memory memory = Memory::Device);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceAddress address() const { return address_; }
    std::size_t size() const { return bytes_; }
    void* mapped() const { return mapped_; }   // Readback and Upload only
    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

    // VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32_UINT, and their two-channel R32G32 twins (a texel is
    // two words: the grid's pair sweeps, only where Context::pair_texels()).
    enum class Texel { Float, Uint, Float2, Uint2 };
    // The whole buffer as a storage texel buffer of that format, made on first use and kept.
    // The buffer's size must be a whole number of texels within maxTexelBufferElements
    // (Simulation::create checks the grid's fields and the particles' lists against it).
    VkBufferView texel_view(Texel format) const;

    // Blocking copies through a temporary staging buffer: setup, tests and --dump only.
    void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
    void download(void* data, std::size_t bytes, std::size_t offset = 0) const;
    template <class T>
    void upload(const std::vector<T>& v, std::size_t offset = 0) { upload(v.data(), v.size() * sizeof(T), offset); }
    template <class T>
    std::vector<T> download_as(std::size_t offset = 0, std::size_t count = 0) const {
        std::vector<T> v(count ? count : (bytes_ - offset) / sizeof(T));
        download(v.data(), v.size() * sizeof(T), offset);
        return v;
    }
    // Makes device writes visible to the host (non-coherent readback memory).
    void invalidate() const;

private:
    void release();
    Context* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceAddress address_ = 0;
    std::size_t bytes_ = 0;
    void* mapped_ = nullptr;
    bool coherent_ = true;
    mutable VkBufferView views_[4] = {VK_NULL_HANDLE, VK_NULL_HANDLE, VK_NULL_HANDLE, VK_NULL_HANDLE};
};

}  // namespace slosh::gpu
