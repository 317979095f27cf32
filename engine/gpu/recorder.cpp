#include "gpu/recorder.hpp"

#include <stdexcept>
#include <string>

#include "gpu/context.hpp"

namespace slosh::gpu {

TimestampPool::TimestampPool(Context& ctx, std::uint32_t capacity) : ctx_(ctx), capacity_(capacity) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = capacity;
    SLOSH_VK(vkCreateQueryPool(ctx.device(), &qi, nullptr, &pool_));
    vkResetQueryPool(ctx.device(), pool_, 0, capacity);
}

TimestampPool::~TimestampPool() { vkDestroyQueryPool(ctx_.device(), pool_, nullptr); }

std::vector<double> TimestampPool::read(std::uint32_t count) const {
    std::vector<std::uint64_t> raw(count);
    if (count)
        SLOSH_VK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, count, count * sizeof(std::uint64_t),
                                       raw.data(), sizeof(std::uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    std::vector<double> ns(count);
    for (std::uint32_t k = 0; k < count; ++k)
        ns[k] = double(raw[k] - raw[0]) * ctx_.timestamp_period_ns();
    return ns;
}

Recorder::Recorder(VkCommandBuffer cmd, VkDeviceAddress status, TimestampPool* timestamps)
    : cmd_(cmd), status_(status), timestamps_(cmd ? timestamps : nullptr) {
    if (timestamps_) vkCmdResetQueryPool(cmd_, timestamps_->handle(), 0, timestamps_->capacity());
}

Recorder Recorder::dry() { return Recorder(VK_NULL_HANDLE, 0, nullptr); }

std::uint32_t Recorder::tag() const {
    if (passes_.empty()) throw std::logic_error("slosh: a dispatch was recorded outside any pass");
    return std::uint32_t(passes_.size() - 1);
}

void Recorder::stamp() {
    if (!timestamps_ || stamps_ >= timestamps_->capacity()) return;
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamps_->handle(), stamps_++);
}

void Recorder::pass(std::string_view name, int step) {
    stamp();
    passes_.push_back({name, step, 0});
}

void Recorder::finish() { stamp(); }

void Recorder::barrier() {
    if (dry_run()) return;
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                       VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
    const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    vkCmdPipelineBarrier(cmd_, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void Recorder::dispatch_raw(const Kernel& k, std::uint32_t tx, std::uint32_t ty, const void* push,
                            std::uint32_t bytes) {
    if (tx == 0 || ty == 0) return;
    ++dispatches_;
    if (!passes_.empty()) ++passes_.back().dispatches;
    if (dry_run()) return;
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
    vkCmdPushConstants(cmd_, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, push);
    vkCmdDispatch(cmd_, (tx + k.local_x() - 1) / k.local_x(), (ty + k.local_y() - 1) / k.local_y(), 1);
    barrier();
}

void Recorder::dispatch_indirect_raw(const Kernel& k, const Buffer& args, std::size_t offset, const void* push,
                                     std::uint32_t bytes) {
    ++dispatches_;
    if (!passes_.empty()) ++passes_.back().dispatches;
    if (dry_run()) return;
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
    vkCmdPushConstants(cmd_, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, push);
    vkCmdDispatchIndirect(cmd_, args.handle(), offset);
    barrier();
}

void Recorder::texels(const Kernel& k, std::initializer_list<const Buffer*> buffers) {
    if (buffers.size() != k.texels().size() || buffers.size() > kMaxTexels)
        throw std::logic_error("slosh: kernel " + k.name() + " takes " + std::to_string(k.texels().size()) +
                               " texel buffers, not " + std::to_string(buffers.size()));
    if (dry_run()) return;
    VkBufferView views[kMaxTexels];
    VkWriteDescriptorSet writes[kMaxTexels];
    std::uint32_t b = 0;
    for (const Buffer* buffer : buffers) {
        views[b] = buffer->texel_view(k.texels()[b]);
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        writes[b].pTexelBufferView = &views[b];
        ++b;
    }
    k.context().push_descriptor_set()(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout(), 0, b, writes);
}

void Recorder::fill(const Buffer& b, std::uint32_t value) {
    if (dry_run()) return;
    vkCmdFillBuffer(cmd_, b.handle(), 0, VK_WHOLE_SIZE, value);
    barrier();
}

void Recorder::fill(const Buffer& b, std::size_t offset, std::size_t bytes, std::uint32_t value) {
    if (dry_run() || bytes == 0) return;
    vkCmdFillBuffer(cmd_, b.handle(), offset, bytes, value);
    barrier();
}

void Recorder::update(const Buffer& b, const void* data, std::uint32_t bytes, std::size_t offset) {
    if (dry_run()) return;
    vkCmdUpdateBuffer(cmd_, b.handle(), offset, bytes, data);
    barrier();
}

void Recorder::copy(const Buffer& src, const Buffer& dst, std::size_t bytes, std::size_t src_offset,
                    std::size_t dst_offset) {
    if (dry_run() || bytes == 0) return;
    VkBufferCopy region{src_offset, dst_offset, bytes};
    vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
    barrier();
}

void Recorder::to_host() {
    if (dry_run()) return;
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

}  // namespace slosh::gpu
