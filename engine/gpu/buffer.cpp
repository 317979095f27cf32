#include "gpu/buffer.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "gpu/context.hpp"

namespace slosh::gpu {

Buffer::Buffer(Context& ctx, std::size_t bytes, Memory memory) : ctx_(&ctx), bytes_(bytes) {
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = bytes;
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
               VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    SLOSH_VK(vkCreateBuffer(ctx.device(), &bi, nullptr, &buffer_));

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
    std::uint32_t type = 0;
    switch (memory) {
    case Memory::Device:
        type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        break;
    case Memory::Readback:
        type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT,
                               VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        break;
    case Memory::Upload:
        type = ctx.memory_type(req.memoryTypeBits,
                               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        break;
    }
    coherent_ = ctx.memory().memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.pNext = &flags;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    SLOSH_VK(vkAllocateMemory(ctx.device(), &ai, nullptr, &memory_));
    SLOSH_VK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));
    if (memory != Memory::Device) SLOSH_VK(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));

    VkBufferDeviceAddressInfo ad{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
    ad.buffer = buffer_;
    address_ = vkGetBufferDeviceAddress(ctx.device(), &ad);
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
    if (!ctx_) return;
    for (VkBufferView& v : views_)
        if (v) vkDestroyBufferView(ctx_->device(), std::exchange(v, VK_NULL_HANDLE), nullptr);
    if (mapped_) vkUnmapMemory(ctx_->device(), memory_);
    if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
    if (memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
    ctx_ = nullptr;
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = std::exchange(o.ctx_, nullptr);
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
        address_ = std::exchange(o.address_, 0);
        bytes_ = std::exchange(o.bytes_, 0);
        mapped_ = std::exchange(o.mapped_, nullptr);
        coherent_ = o.coherent_;
        for (int k = 0; k < 4; ++k) views_[k] = std::exchange(o.views_[k], VK_NULL_HANDLE);
    }
    return *this;
}

VkBufferView Buffer::texel_view(Texel format) const {
    VkBufferView& view = views_[static_cast<int>(format)];
    if (view) return view;
    const std::size_t word_bytes = (format == Texel::Float2 || format == Texel::Uint2) ? 8 : 4;
    const std::size_t texels = bytes_ / word_bytes;
    if (bytes_ % word_bytes != 0 || texels > ctx_->limits().maxTexelBufferElements)
        throw std::length_error("slosh: a " + std::to_string(bytes_) + "-byte buffer cannot be a texel buffer (" +
                                std::to_string(ctx_->limits().maxTexelBufferElements) + " texels of " +
                                std::to_string(word_bytes) + " bytes at most on this device)");
    static constexpr VkFormat kFormats[] = {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32_UINT, VK_FORMAT_R32G32_SFLOAT,
                                            VK_FORMAT_R32G32_UINT};
    VkBufferViewCreateInfo vi{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    vi.buffer = buffer_;
    vi.format = kFormats[static_cast<int>(format)];
    vi.offset = 0;
    vi.range = VK_WHOLE_SIZE;
    SLOSH_VK(vkCreateBufferView(ctx_->device(), &vi, nullptr, &view));
    return view;
}

void Buffer::invalidate() const {
    if (coherent_ || !mapped_) return;
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = memory_;
    range.size = VK_WHOLE_SIZE;
    SLOSH_VK(vkInvalidateMappedMemoryRanges(ctx_->device(), 1, &range));
}

void Buffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
    if (bytes == 0) return;
    Buffer staging(*ctx_, bytes, Memory::Readback);
    std::memcpy(staging.mapped(), data, bytes);
    if (!staging.coherent_) {
        VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
        range.memory = staging.memory_;
        range.size = VK_WHOLE_SIZE;
        SLOSH_VK(vkFlushMappedMemoryRanges(ctx_->device(), 1, &range));
    }
    ctx_->run_now([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, offset, bytes};
        vkCmdCopyBuffer(cmd, staging.handle(), buffer_, 1, &region);
    });
}

void Buffer::download(void* data, std::size_t bytes, std::size_t offset) const {
    if (bytes == 0) return;
    Buffer staging(*ctx_, bytes, Memory::Readback);
    ctx_->run_now([&](VkCommandBuffer cmd) {
        VkBufferCopy region{offset, 0, bytes};
        vkCmdCopyBuffer(cmd, buffer_, staging.handle(), 1, &region);
        // Transfer writes -> host reads of the mapped staging memory.
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb,
                             0, nullptr, 0, nullptr);
    });
    staging.invalidate();
    std::memcpy(data, staging.mapped(), bytes);
}

}  // namespace slosh::gpu
