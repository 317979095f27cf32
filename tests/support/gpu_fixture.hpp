#pragma once
// One Vulkan context per test with validation on; every GPU test ends by checking that no
// validation message was seen (the destructor CHECKs it, so no test can forget).
#include <catch2/catch.hpp>

#include <functional>
#include <memory>

#include "gpu/context.hpp"
#include "gpu/recorder.hpp"
#include "gpu/status.hpp"

namespace slosh::test {

class GpuFixture {
public:
    GpuFixture() {
        auto r = gpu::Context::create({"", /*validation=*/true});
        if (!r) FAIL("cannot create a Vulkan context: " << r.error());
        ctx = std::move(r.value());
        // The frame's status header (gpu/status.hpp).
        status = gpu::Buffer(*ctx, sizeof(gpu::StatusHeader), gpu::Memory::Readback);
        clear_status();
    }
    ~GpuFixture() {
        for (const std::string& m : ctx->validation_messages()) UNSCOPED_INFO(m);
        CHECK(ctx->validation_message_count() == 0);
    }

    // Records `work` as one pass and runs it to completion.
    void run(const std::function<void(gpu::Recorder&)>& work) {
        ctx->run_now([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(cmd, status.address());
            rec.pass("test");
            work(rec);
            rec.to_host();
        });
    }

    void clear_status() {
        const gpu::StatusHeader none;
        status.upload(&none, sizeof(none));
    }
    std::uint32_t first_bad_tag() const { return status.download_as<std::uint32_t>(0, 1)[0]; }

    std::unique_ptr<gpu::Context> ctx;
    gpu::Buffer status;
};

}  // namespace slosh::test
