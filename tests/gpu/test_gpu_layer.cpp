// The gpu layer (engine/gpu) on its own, with validation on through the fixture: the
// validation net itself, Buffer, Kernel, Recorder and TimestampPool, device choice, and the
// frame pipeline's host arena.
#include <catch2/catch.hpp>

#include <vulkan/vulkan.h>

#include "gpu/context.hpp"

using namespace slosh;

// --- the validation net ----------------------------------------------------------------------

TEST_CASE("the validation net catches a deliberate error", "[validation]") {
    auto ctx = gpu::Context::create({"", true});
    REQUIRE(ctx);
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = 0;   // VUID-VkBufferCreateInfo-size-00912: size must be greater than 0
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCreateBuffer((*ctx)->device(), &bi, nullptr, &buffer);
    if (buffer) vkDestroyBuffer((*ctx)->device(), buffer, nullptr);
    CHECK((*ctx)->validation_message_count() >= 1);
}
