#pragma once
// The Vulkan instance, the chosen device and its compute queue. Headless: no surface.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "slosh/device.hpp"
#include "slosh/result.hpp"

namespace slosh::gpu {

class Recorder;

struct ContextOptions {
    std::string device;        // "" = best; an index ("1") or part of a name ("llvmpipe")
    bool validation = false;   // VK_LAYER_KHRONOS_validation + a messenger counting messages
};

// Aborts with the call site and VkResult text: only for failures that mean a broken
// driver or an engine bug (user-facing failures are Results at the edges).
void check(VkResult r, const char* what);
#define SLOSH_VK(call) ::slosh::gpu::check((call), #call)

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkDevice device() const { return device_; }
    VkPhysicalDevice physical() const { return physical_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family() const { return family_; }
    const DeviceInfo& info() const { return info_; }
    const VkPhysicalDeviceLimits& limits() const { return limits_; }
    const VkPhysicalDeviceMemoryProperties& memory() const { return memory_; }
    VkCommandPool pool() const { return pool_; }
    double timestamp_period_ns() const { return limits_.timestampPeriod; }
    // VK_KHR_push_descriptor's vkCmdPushDescriptorSetKHR (required: the solver sweeps read their
    // fields through storage texel buffers, gpu/kernel.hpp).
    PFN_vkCmdPushDescriptorSetKHR push_descriptor_set() const { return push_descriptor_set_; }
    // Storage texel buffers of two 32-bit channels (R32G32_SFLOAT and R32G32_UINT, with the
    // shaderStorageImageExtendedFormats feature, enabled when present): the grid's Jacobi sweeps
    // then take two cells a texel (grid.glsl GRID_PAIRS); without them, one.
    bool pair_texels() const { return pair_texels_; }

    // Validation messages (warnings and errors) seen since creation.
    std::size_t validation_message_count() const;
    std::vector<std::string> validation_messages() const;

    // Records with `record`, submits, and waits: uploads, downloads and tests only,
    // never the per-frame path.
    void run_now(const std::function<void(VkCommandBuffer)>& record);
    // How many times run_now() has waited for the queue.
    std::uint64_t blocking_submits() const { return blocking_submits_; }

    std::uint32_t memory_type(std::uint32_t allowed, VkMemoryPropertyFlags want,
                              VkMemoryPropertyFlags prefer = 0) const;

private:
    Context() = default;
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT*,
                                                     void*);
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    std::uint32_t family_ = 0;
    DeviceInfo info_;
    VkPhysicalDeviceLimits limits_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    PFN_vkCmdPushDescriptorSetKHR push_descriptor_set_ = nullptr;
    bool pair_texels_ = false;
    mutable std::mutex messages_mutex_;
    std::vector<std::string> messages_;
    std::uint64_t blocking_submits_ = 0;
};

}  // namespace slosh::gpu
