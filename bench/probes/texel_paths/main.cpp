// A probe, not part of the build: one Jacobi pressure sweep (pressure.comp's arithmetic) through
// seven memory paths, to find what a stencil kernel costs on llvmpipe (docs/architecture.md,
// "Kernels on llvmpipe: fields a stencil reads are texel buffers"), and K = 2, 4, 8 sweeps per
// dispatch in shared memory (tile.comp: a 16 x 16 tile with a halo of K; the same result), to
// see whether fewer dispatches pay there, and two cells a texel (pair.comp: R32G32 views, the
// engine's pressure_pairs). Build and run from this folder:
//   for s in bda ssbo texel texel_img simg simg_check eng tile pair; do
//     glslangValidator -V --target-env vulkan1.2 $s.comp -o $s.spv; done
//   g++ -std=c++20 -O2 main.cpp -o texel_paths -lvulkan && ./texel_paths 512 40 7
// Arguments: N (interior cells per side), sweeps per timing, rounds. Prints the median ns per
// cell and sweep of each path, and any path whose result differs from the first's.
#include <vulkan/vulkan.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>
#define CK(x) do { VkResult r_ = (x); if (r_ != VK_SUCCESS) { std::fprintf(stderr, "%s -> %d\n", #x, r_); std::exit(1); } } while (0)
static VkDevice dev; static VkPhysicalDevice phys; static VkPhysicalDeviceMemoryProperties memp;
struct Buf { VkBuffer b; VkDeviceMemory m; void* p; VkDeviceAddress a; VkBufferView view, view2; };   // view2: R32G32 (pair.comp)
static Buf make_buf(size_t bytes, VkFormat fmt) {
    Buf B{};
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = bytes;
    ci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
               VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    CK(vkCreateBuffer(dev, &ci, nullptr, &B.b));
    VkMemoryRequirements req; vkGetBufferMemoryRequirements(dev, B.b, &req);
    uint32_t t = 0;
    for (; t < memp.memoryTypeCount; ++t)
        if ((req.memoryTypeBits >> t & 1) && (memp.memoryTypes[t].propertyFlags & (VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) == (VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) break;
    VkMemoryAllocateFlagsInfo fi{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO}; fi.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, &fi}; ai.allocationSize = req.size; ai.memoryTypeIndex = t;
    CK(vkAllocateMemory(dev, &ai, nullptr, &B.m)); CK(vkBindBufferMemory(dev, B.b, B.m, 0));
    CK(vkMapMemory(dev, B.m, 0, bytes, 0, &B.p));
    VkBufferDeviceAddressInfo bi{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO}; bi.buffer = B.b; B.a = vkGetBufferDeviceAddress(dev, &bi);
    VkBufferViewCreateInfo vi{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO}; vi.buffer = B.b; vi.format = fmt; vi.range = VK_WHOLE_SIZE;
    CK(vkCreateBufferView(dev, &vi, nullptr, &B.view));
    vi.format = fmt == VK_FORMAT_R32_UINT ? VK_FORMAT_R32G32_UINT : VK_FORMAT_R32G32_SFLOAT;
    CK(vkCreateBufferView(dev, &vi, nullptr, &B.view2));
    return B;
}
static std::vector<char> read(const std::string& f) { std::ifstream s(f, std::ios::binary); return {std::istreambuf_iterator<char>(s), {}}; }
constexpr int NV = 11;
int main(int argc, char** argv) {
    int N = argc > 1 ? std::atoi(argv[1]) : 512, iters = argc > 2 ? std::atoi(argv[2]) : 40, rounds = argc > 3 ? std::atoi(argv[3]) : 5;
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO}; app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO}; ici.pApplicationInfo = &app;
    VkInstance inst; CK(vkCreateInstance(&ici, nullptr, &inst));
    uint32_t n = 1; CK(vkEnumeratePhysicalDevices(inst, &n, &phys)); vkGetPhysicalDeviceMemoryProperties(phys, &memp);
    float prio = 1; VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO}; qci.queueCount = 1; qci.pQueuePriorities = &prio;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES}; f12.bufferDeviceAddress = VK_TRUE; f12.scalarBlockLayout = VK_TRUE;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    f2.features.shaderStorageImageExtendedFormats = VK_TRUE;   // rg32f, rg32ui (pair.comp)
    f2.features.shaderStorageImageReadWithoutFormat = VK_FALSE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2}; dci.queueCreateInfoCount = 1; dci.pQueueCreateInfos = &qci;
    CK(vkCreateDevice(phys, &dci, nullptr, &dev)); VkQueue q; vkGetDeviceQueue(dev, 0, 0, &q);
    int S = N + 2; size_t cells = size_t(S) * S;
    Buf P[2] = {make_buf(cells * 4, VK_FORMAT_R32_SFLOAT), make_buf(cells * 4, VK_FORMAT_R32_SFLOAT)};
    Buf D = make_buf(cells * 4, VK_FORMAT_R32_SFLOAT), F = make_buf(cells * 4, VK_FORMAT_R32_UINT);
    // a box obstacle in the middle and walls; div a smooth mode
    auto* f = (uint32_t*)F.p; auto* d = (float*)D.p;
    auto solid = [&](int i, int j) { return i == 0 || j == 0 || i == S - 1 || j == S - 1 || (i > N / 3 && i < N / 2 && j > N / 3 && j < N / 2); };
    for (int j = 0; j < S; ++j) for (int i = 0; i < S; ++i) {
        uint32_t w = solid(i, j) ? 1u : 0u;
        if (!w) { w |= (solid(i - 1, j) ? 2u : 0u) | (solid(i + 1, j) ? 4u : 0u) | (solid(i, j - 1) ? 8u : 0u) | (solid(i, j + 1) ? 16u : 0u); }
        f[i + S * j] = w; d[i + S * j] = w & 1u ? 0.f : std::sin(3.1f * i / N) * std::cos(2.3f * j / N);
    }
    const char* names[] = {"bda", "ssbo", "texel", "texel_img", "simg", "simg_check", "eng", "tile", "tile", "tile", "pair"};
    const int KS[NV] = {1, 1, 1, 1, 1, 1, 1, 2, 4, 8, 1};   // sweeps per dispatch (tile.comp's K)
    VkDescriptorType out_t[] = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER};
    VkDescriptorType in_t[] = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER};
    VkDescriptorPoolSize ps[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 64}, {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 64}, {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 64}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO}; pci.maxSets = 32; pci.poolSizeCount = 3; pci.pPoolSizes = ps;
    VkDescriptorPool pool; CK(vkCreateDescriptorPool(dev, &pci, nullptr, &pool));
    VkCommandPoolCreateInfo cpci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO}; cpci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    VkCommandPool cp; CK(vkCreateCommandPool(dev, &cpci, nullptr, &cp));
    VkQueryPoolCreateInfo qpci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO}; qpci.queryType = VK_QUERY_TYPE_TIMESTAMP; qpci.queryCount = 2;
    VkQueryPool qp; CK(vkCreateQueryPool(dev, &qpci, nullptr, &qp));
    VkPhysicalDeviceProperties props; vkGetPhysicalDeviceProperties(phys, &props);
    struct V { VkPipeline pipe; VkPipelineLayout lay; VkDescriptorSet set[2]; };
    std::vector<V> vs;
    for (int k = 0; k < NV; ++k) {
        V v{};
        auto code = read(std::string(names[k]) + ".spv");
        VkShaderModuleCreateInfo sci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO}; sci.codeSize = code.size(); sci.pCode = (uint32_t*)code.data();
        VkShaderModule mod; CK(vkCreateShaderModule(dev, &sci, nullptr, &mod));
        VkPushConstantRange pr{VK_SHADER_STAGE_COMPUTE_BIT, 0, k == 0 ? 40u : 20u};
        VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
        VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO}; lci.pushConstantRangeCount = 1; lci.pPushConstantRanges = &pr;
        if (k > 0) {
            VkDescriptorSetLayoutBinding b[4]{};
            for (int i = 0; i < 4; ++i) { b[i].binding = i; b[i].descriptorCount = 1; b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT; b[i].descriptorType = i == 0 ? out_t[k] : in_t[k]; }
            VkDescriptorSetLayoutCreateInfo dli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO}; dli.bindingCount = 4; dli.pBindings = b;
            CK(vkCreateDescriptorSetLayout(dev, &dli, nullptr, &dsl)); lci.setLayoutCount = 1; lci.pSetLayouts = &dsl;
        }
        CK(vkCreatePipelineLayout(dev, &lci, nullptr, &v.lay));
        VkComputePipelineCreateInfo cci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO}; cci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, mod, "main"}; cci.layout = v.lay;
        VkSpecializationMapEntry me{0, 0, 4};
        VkSpecializationInfo spi{1, &me, 4, &KS[k]};
        cci.stage.pSpecializationInfo = &spi;
        CK(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cci, nullptr, &v.pipe));
        if (k > 0) for (int s = 0; s < 2; ++s) {
            VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO}; dai.descriptorPool = pool; dai.descriptorSetCount = 1; dai.pSetLayouts = &dsl;
            CK(vkAllocateDescriptorSets(dev, &dai, &v.set[s]));
            Buf* bs[4] = {&P[1 - s], &P[s], &D, &F};
            VkDescriptorBufferInfo bi[4]; VkWriteDescriptorSet w[4]{};
            for (int i = 0; i < 4; ++i) {
                bi[i] = {bs[i]->b, 0, VK_WHOLE_SIZE};
                w[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}; w[i].dstSet = v.set[s]; w[i].dstBinding = i; w[i].descriptorCount = 1; w[i].descriptorType = i == 0 ? out_t[k] : in_t[k];
                if (w[i].descriptorType == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) w[i].pBufferInfo = &bi[i]; else w[i].pTexelBufferView = k == NV - 1 ? &bs[i]->view2 : &bs[i]->view;
            }
            vkUpdateDescriptorSets(dev, 4, w, 0, nullptr);
        }
        vs.push_back(v);
    }
    std::vector<std::vector<double>> ns(NV);
    std::vector<float> ref;
    for (int r = 0; r < rounds; ++r) for (int k = 0; k < NV; ++k) {
        std::memset(P[0].p, 0, cells * 4); std::memset(P[1].p, 0, cells * 4);
        VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO}; cai.commandPool = cp; cai.commandBufferCount = 1;
        VkCommandBuffer cb; CK(vkAllocateCommandBuffers(dev, &cai, &cb));
        VkCommandBufferBeginInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO}; CK(vkBeginCommandBuffer(cb, &cbi));
        vkCmdResetQueryPool(cb, qp, 0, 2);
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, vs[k].pipe);
        vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, qp, 0);
        for (int it = 0; it < iters / KS[k]; ++it) {
            int s = it & 1;
            if (k == 0) {
                struct { VkDeviceAddress o, i, d, f; int W; float h2; } pcv{P[1 - s].a, P[s].a, D.a, F.a, N, 1.0f / (N * N)};
                vkCmdPushConstants(cb, vs[k].lay, VK_SHADER_STAGE_COMPUTE_BIT, 0, 40, &pcv);
            } else {
                struct { int W; float h2; uint32_t parity, stop, check; } pcv{N, 1.0f / (N * N), 2u, 0u, 0u};
                vkCmdPushConstants(cb, vs[k].lay, VK_SHADER_STAGE_COMPUTE_BIT, 0, 20, &pcv);
                vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, vs[k].lay, 0, 1, &vs[k].set[s], 0, nullptr);
            }
            vkCmdDispatch(cb, k == NV - 1 ? (S / 2 + 15) / 16 : (N + 15) / 16, (N + 15) / 16, 1);   // pair: a texel a pair
            VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER}; mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT; mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
            vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
        }
        vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, qp, 1);
        CK(vkEndCommandBuffer(cb));
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO}; si.commandBufferCount = 1; si.pCommandBuffers = &cb;
        CK(vkQueueSubmit(q, 1, &si, VK_NULL_HANDLE)); CK(vkQueueWaitIdle(q));
        uint64_t ts[2]; CK(vkGetQueryPoolResults(dev, qp, 0, 2, sizeof ts, ts, 8, VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        double nspc = (ts[1] - ts[0]) * props.limits.timestampPeriod / iters / (double(N) * N);
        ns[k].push_back(nspc);
        vkFreeCommandBuffers(dev, cp, 1, &cb);
        const int last = (iters / KS[k]) & 1;
        std::vector<float> out((float*)P[last].p, (float*)P[last].p + cells);
        if (ref.empty()) ref = out;
        else if (std::memcmp(ref.data(), out.data(), cells * 4) != 0) { double m = 0; for (size_t i = 0; i < cells; ++i) m = std::max(m, (double)std::abs(ref[i] - out[i])); std::printf("  %s differs: max %.3g\n", names[k], m); }
    }
    for (int k = 0; k < NV; ++k) { auto v = ns[k]; std::sort(v.begin(), v.end()); std::printf("%-10s K=%d N=%d  median %.2f ns/cell/sweep  (min %.2f max %.2f)\n", names[k], KS[k], N, v[v.size() / 2], v.front(), v.back()); }
}
