#include "gpu/context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace slosh::gpu {

void check(VkResult r, const char* what) {
    if (r == VK_SUCCESS) return;
    std::fprintf(stderr, "slosh: internal Vulkan failure: %s returned %d\n", what, int(r));
    std::abort();
}

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

const char* type_name(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

// Discrete GPU > integrated > virtual > CPU (lavapipe).
int preference(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
    }
}

std::string version_text(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

const std::string kInstallHint =
    "install a Vulkan driver: on Debian `apt-get install mesa-vulkan-drivers` (lavapipe, runs on "
    "the CPU) or your GPU vendor's driver";

Result<VkInstance> make_instance(bool validation) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "slosh";
    app.pEngineName = "slosh";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> layers, extensions;
    if (validation) {
        std::uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        vkEnumerateInstanceLayerProperties(&n, props.data());
        const bool found = std::any_of(props.begin(), props.end(), [](const VkLayerProperties& p) {
            return std::strcmp(p.layerName, kValidationLayer) == 0;
        });
        if (!found)
            return Result<VkInstance>::failure(ErrorKind::NoDriver,
                "Vulkan validation was requested but VK_LAYER_KHRONOS_validation is not installed; "
                "on Debian `apt-get install vulkan-validationlayers`");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = std::uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = std::uint32_t(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
        return Result<VkInstance>::failure(ErrorKind::NoDriver, "No Vulkan driver found: " + kInstallHint + ".");
    if (r != VK_SUCCESS)
        return Result<VkInstance>::failure(ErrorKind::NoDriver, "vkCreateInstance failed (VkResult " +
                                           std::to_string(int(r)) + ")");
    return instance;
}

struct Candidate {
    VkPhysicalDevice handle;
    DeviceInfo info;
    std::uint32_t family;
    int score;
};

std::vector<Candidate> describe(VkInstance instance) {
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> handles(n);
    vkEnumeratePhysicalDevices(instance, &n, handles.data());
    std::vector<Candidate> out;
    for (std::uint32_t k = 0; k < n; ++k) {
        VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
        VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
        props.pNext = &driver;
        driver.pNext = &maintenance3;
        vkGetPhysicalDeviceProperties2(handles[k], &props);
        VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
        VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        features.pNext = &f12;
        if (props.properties.apiVersion >= VK_API_VERSION_1_2)
            vkGetPhysicalDeviceFeatures2(handles[k], &features);
        VkPhysicalDeviceMemoryProperties mem;
        vkGetPhysicalDeviceMemoryProperties(handles[k], &mem);

        Candidate c{handles[k], {}, 0, preference(props.properties.deviceType)};
        c.info.index = int(k);
        c.info.name = props.properties.deviceName;
        c.info.type = type_name(props.properties.deviceType);
        c.info.api_version = version_text(props.properties.apiVersion);
        c.info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
        c.info.max_allocation_bytes = maintenance3.maxMemoryAllocationSize;
        c.info.max_texel_buffer_elements = props.properties.limits.maxTexelBufferElements;
        for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
            if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
                c.info.device_local_bytes = std::max<std::uint64_t>(c.info.device_local_bytes,
                                                                    mem.memoryHeaps[h].size);

        std::uint32_t nf = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(handles[k], &nf, nullptr);
        std::vector<VkQueueFamilyProperties> families(nf);
        vkGetPhysicalDeviceQueueFamilyProperties(handles[k], &nf, families.data());
        std::uint32_t ne = 0;
        vkEnumerateDeviceExtensionProperties(handles[k], nullptr, &ne, nullptr);
        std::vector<VkExtensionProperties> extensions(ne);
        vkEnumerateDeviceExtensionProperties(handles[k], nullptr, &ne, extensions.data());
        const bool push_descriptor = std::any_of(extensions.begin(), extensions.end(), [](const VkExtensionProperties& e) {
            return std::string_view(e.extensionName) == VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
        });
        int family = -1;
        for (std::uint32_t q = 0; q < nf && family < 0; ++q)
            if (families[q].queueFlags & VK_QUEUE_COMPUTE_BIT) family = int(q);

        if (props.properties.apiVersion < VK_API_VERSION_1_2)
            c.info.refusal = "Vulkan " + c.info.api_version + " < 1.2";
        else if (!f12.bufferDeviceAddress)
            c.info.refusal = "no bufferDeviceAddress feature";
        else if (family < 0)
            c.info.refusal = "no compute queue";
        else if (!push_descriptor)
            c.info.refusal = "no " VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
        else if (props.properties.limits.maxPushConstantsSize < 128)
            c.info.refusal = "push constants < 128 bytes";
        c.info.usable = c.info.refusal.empty();
        c.family = family < 0 ? 0 : std::uint32_t(family);
        out.push_back(std::move(c));
    }
    return out;
}

std::string lower(std::string s) {
    for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return s;
}

Result<Candidate> choose(const std::vector<Candidate>& all, const std::string& wanted) {
    if (all.empty())
        return Result<Candidate>::failure(ErrorKind::NoDevice, "No Vulkan device found: " + kInstallHint + ".");
    std::string refused;
    for (const Candidate& c : all)
        if (!c.info.usable) refused += "; [" + std::to_string(c.info.index) + "] " + c.info.name +
                                      ": " + c.info.refusal;
    if (!wanted.empty()) {
        const bool numeric = std::all_of(wanted.begin(), wanted.end(),
                                         [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
        for (const Candidate& c : all) {
            const bool match = numeric ? std::to_string(c.info.index) == wanted
                                       : lower(c.info.name).find(lower(wanted)) != std::string::npos;
            if (!match) continue;
            if (!c.info.usable)
                return Result<Candidate>::failure(ErrorKind::NoDevice, "--device " + wanted + ": " + c.info.name +
                                                  " cannot run slosh: " + c.info.refusal);
            return c;
        }
        std::string names;
        for (const Candidate& c : all)
            names += (names.empty() ? "" : ", ") + std::to_string(c.info.index) + " (" + c.info.name + ")";
        return Result<Candidate>::failure(ErrorKind::NoDevice, "--device " + wanted + ": no such device; allowed: " + names);
    }
    const Candidate* best = nullptr;
    for (const Candidate& c : all)
        if (c.info.usable && (!best || c.score > best->score)) best = &c;
    if (!best)
        return Result<Candidate>::failure(ErrorKind::NoDevice, "No usable Vulkan device" + refused + ". " + kInstallHint + ".");
    return *best;
}

}  // namespace

}  // namespace slosh::gpu

namespace slosh {

Result<std::vector<DeviceInfo>> list_devices() {
    using gpu::describe;
    using gpu::make_instance;
    using gpu::kInstallHint;
    auto instance = make_instance(false);
    if (!instance) return Result<std::vector<DeviceInfo>>(instance.failure_info());
    std::vector<DeviceInfo> out;
    for (gpu::Candidate& c : describe(*instance)) out.push_back(std::move(c.info));
    vkDestroyInstance(*instance, nullptr);
    if (out.empty())
        return Result<std::vector<DeviceInfo>>::failure(ErrorKind::NoDevice, "No Vulkan device found: " + kInstallHint + ".");
    return out;
}

}  // namespace slosh

namespace slosh::gpu {

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
    auto* self = static_cast<Context*>(user);
    const char* level = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning";
    std::string text = std::string("[validation ") + level + "] " + (data->pMessage ? data->pMessage : "");
    std::fprintf(stderr, "%s\n", text.c_str());
    std::lock_guard lock(self->messages_mutex_);
    self->messages_.push_back(std::move(text));
    return VK_FALSE;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
    using R = Result<std::unique_ptr<Context>>;
    auto instance = make_instance(options.validation);
    if (!instance) return R(instance.failure_info());
    std::unique_ptr<Context> ctx(new Context());
    ctx->instance_ = *instance;

    if (options.validation) {
        VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = &Context::on_message;
        mi.pUserData = ctx.get();
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx->instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) return R::failure(ErrorKind::NoDriver, "VK_EXT_debug_utils is missing: cannot watch validation messages");
        SLOSH_VK(create(ctx->instance_, &mi, nullptr, &ctx->messenger_));
    }

    auto chosen = choose(describe(ctx->instance_), options.device);
    if (!chosen) return R(chosen.failure_info());
    ctx->physical_ = chosen->handle;
    ctx->family_ = chosen->family;
    ctx->info_ = chosen->info;
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(ctx->physical_, &props);
    ctx->limits_ = props.limits;
    vkGetPhysicalDeviceMemoryProperties(ctx->physical_, &ctx->memory_);

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = ctx->family_;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures present;
    vkGetPhysicalDeviceFeatures(ctx->physical_, &present);
    auto storage_texels = [&](VkFormat format) {
        VkFormatProperties fp;
        vkGetPhysicalDeviceFormatProperties(ctx->physical_, format, &fp);
        return (fp.bufferFeatures & VK_FORMAT_FEATURE_STORAGE_TEXEL_BUFFER_BIT) != 0;
    };
    ctx->pair_texels_ = present.shaderStorageImageExtendedFormats && storage_texels(VK_FORMAT_R32G32_SFLOAT) &&
                        storage_texels(VK_FORMAT_R32G32_UINT);
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.bufferDeviceAddress = VK_TRUE;
    f12.hostQueryReset = VK_TRUE;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &f12;
    features.features.shaderStorageImageExtendedFormats = ctx->pair_texels_ ? VK_TRUE : VK_FALSE;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = &features;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    const char* extensions[] = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    di.enabledExtensionCount = 1;
    di.ppEnabledExtensionNames = extensions;
    SLOSH_VK(vkCreateDevice(ctx->physical_, &di, nullptr, &ctx->device_));
    vkGetDeviceQueue(ctx->device_, ctx->family_, 0, &ctx->queue_);
    ctx->push_descriptor_set_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(ctx->device_, "vkCmdPushDescriptorSetKHR"));
    if (!ctx->push_descriptor_set_)
        return R::failure(ErrorKind::NoDriver, "vkCmdPushDescriptorSetKHR is missing on " + ctx->info_.name);

    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = ctx->family_;
    SLOSH_VK(vkCreateCommandPool(ctx->device_, &pi, nullptr, &ctx->pool_));
    return R(std::move(ctx));
}

Context::~Context() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroyCommandPool(device_, pool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

std::size_t Context::validation_message_count() const {
    std::lock_guard lock(messages_mutex_);
    return messages_.size();
}

std::vector<std::string> Context::validation_messages() const {
    std::lock_guard lock(messages_mutex_);
    return messages_;
}

void Context::run_now(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    SLOSH_VK(vkAllocateCommandBuffers(device_, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    SLOSH_VK(vkBeginCommandBuffer(cmd, &bi));
    // Earlier submissions' writes (frames in flight) -> this command buffer's reads and writes.
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0,
                         1, &mb, 0, nullptr, 0, nullptr);
    record(cmd);
    SLOSH_VK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    SLOSH_VK(vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
    SLOSH_VK(vkQueueWaitIdle(queue_));   // one-shot work only (uploads, downloads, tests)
    ++blocking_submits_;
    vkFreeCommandBuffers(device_, pool_, 1, &cmd);
}

std::uint32_t Context::memory_type(std::uint32_t allowed, VkMemoryPropertyFlags want,
                                   VkMemoryPropertyFlags prefer) const {
    for (int pass = 0; pass < 2; ++pass) {
        const VkMemoryPropertyFlags need = pass == 0 ? (want | prefer) : want;
        for (std::uint32_t t = 0; t < memory_.memoryTypeCount; ++t)
            if ((allowed & (1u << t)) && (memory_.memoryTypes[t].propertyFlags & need) == need) return t;
    }
    std::fprintf(stderr, "slosh: no Vulkan memory type with flags 0x%x\n", unsigned(want));
    std::abort();
}

}  // namespace slosh::gpu
