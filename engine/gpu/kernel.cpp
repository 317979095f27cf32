#include "gpu/kernel.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "gpu/context.hpp"
#include "slosh_kernels/registry.hpp"

namespace slosh::gpu {

namespace {
const kernels::Spirv& find_spirv(std::string_view name) {
    for (const kernels::Spirv& k : kernels::kAll)
        if (k.name == name) return k;
    std::fprintf(stderr, "slosh: no kernel named %.*s is embedded\n", int(name.size()), name.data());
    std::abort();
}
}  // namespace

Kernel::Kernel(Context& ctx, std::string_view name, std::uint32_t push_bytes, std::uint32_t local_x,
               std::uint32_t local_y, std::vector<std::uint32_t> constants, std::vector<Buffer::Texel> texels)
    : ctx_(ctx), name_(name), push_bytes_(push_bytes), local_{local_x, local_y}, texels_(std::move(texels)) {
    const kernels::Spirv& spirv = find_spirv(name);
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = spirv.words * sizeof(std::uint32_t);
    mi.pCode = spirv.code;
    VkShaderModule module;
    SLOSH_VK(vkCreateShaderModule(ctx.device(), &mi, nullptr, &module));

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    li.pushConstantRangeCount = push_bytes ? 1 : 0;
    li.pPushConstantRanges = &range;
    if (!texels_.empty()) {
        std::vector<VkDescriptorSetLayoutBinding> bindings(texels_.size());
        for (std::uint32_t b = 0; b < bindings.size(); ++b)
            bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
        VkDescriptorSetLayoutCreateInfo di{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        di.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
        di.bindingCount = std::uint32_t(bindings.size());
        di.pBindings = bindings.data();
        SLOSH_VK(vkCreateDescriptorSetLayout(ctx.device(), &di, nullptr, &set_layout_));
        li.setLayoutCount = 1;
        li.pSetLayouts = &set_layout_;
    }
    SLOSH_VK(vkCreatePipelineLayout(ctx.device(), &li, nullptr, &layout_));

    std::vector<std::uint32_t> values{local_x, local_y};
    values.insert(values.end(), constants.begin(), constants.end());
    std::vector<VkSpecializationMapEntry> entries;
    for (std::uint32_t id = 0; id < values.size(); ++id) entries.push_back({id, 4 * id, 4});
    VkSpecializationInfo spec{std::uint32_t(entries.size()), entries.data(), values.size() * 4, values.data()};
    VkComputePipelineCreateInfo pi{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pi.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    pi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pi.stage.module = module;
    pi.stage.pName = "main";
    pi.stage.pSpecializationInfo = &spec;
    pi.layout = layout_;
    SLOSH_VK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &pi, nullptr, &pipeline_));
    vkDestroyShaderModule(ctx.device(), module, nullptr);
}

Kernel::~Kernel() {
    vkDestroyPipeline(ctx_.device(), pipeline_, nullptr);
    vkDestroyPipelineLayout(ctx_.device(), layout_, nullptr);
    if (set_layout_) vkDestroyDescriptorSetLayout(ctx_.device(), set_layout_, nullptr);
}

}  // namespace slosh::gpu
