#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "slosh/result.hpp"

namespace slosh {

struct DeviceInfo {
    int index = -1;                 // position in the Vulkan enumeration (for --device N)
    std::string name;
    std::string type;               // "discrete", "integrated", "virtual", "cpu", "other"
    std::string api_version;
    std::string driver;
    bool usable = false;            // meets slosh's requirements
    std::string refusal;            // why not, when !usable
    std::uint64_t device_local_bytes = 0;
    // The largest single allocation the device allows (maxMemoryAllocationSize); 0 = unknown.
    std::uint64_t max_allocation_bytes = 0;
    // The most texels a texel buffer may hold (maxTexelBufferElements): the grid's solver sweeps
    // read their fields as texel buffers; 0 = unknown.
    std::uint64_t max_texel_buffer_elements = 0;
};

// Every Vulkan device on this machine, usable or not (with the reason).
Result<std::vector<DeviceInfo>> list_devices();

}  // namespace slosh
