#pragma once
// A compute pipeline built from one embedded SPIR-V kernel: its layout holds one push
// constant range (the kernel's typed parameters, buffer addresses included) and, for the
// kernels that read their fields as storage texel buffers (`texels`: the solver sweeps), one
// push-descriptor set of those buffers at bindings 0, 1, ... (Recorder::texels). The
// workgroup size is a specialization constant (ids 0, 1); a kernel's own switches and sizes
// follow from id 2 (so loops over planes unroll).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gpu/buffer.hpp"

namespace slosh::gpu {

class Context;

class Kernel {
public:
    Kernel(Context& ctx, std::string_view name, std::uint32_t push_bytes, std::uint32_t local_x,
           std::uint32_t local_y = 1, std::vector<std::uint32_t> constants = {},
           std::vector<Buffer::Texel> texels = {});
    ~Kernel();
    Kernel(const Kernel&) = delete;
    Kernel& operator=(const Kernel&) = delete;

    VkPipeline pipeline() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    std::uint32_t push_bytes() const { return push_bytes_; }
    std::uint32_t local_x() const { return local_[0]; }
    std::uint32_t local_y() const { return local_[1]; }
    const std::string& name() const { return name_; }
    const std::vector<Buffer::Texel>& texels() const { return texels_; }
    const Context& context() const { return ctx_; }

private:
    Context& ctx_;
    std::string name_;
    std::uint32_t push_bytes_;
    std::uint32_t local_[2];
    std::vector<Buffer::Texel> texels_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace slosh::gpu
