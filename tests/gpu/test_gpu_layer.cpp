// The gpu layer (engine/gpu) and the frame pipeline's host arena on their own, with validation
// on (through the fixture, or checked on each context a test makes): the validation net itself,
// Buffer, Kernel, Recorder and TimestampPool, device choice, and frame::HostArena.
// Every buffer is a few KiB and every dispatch a few thousand threads: the file runs in
// seconds on lavapipe.
#include <catch2/catch.hpp>

#include <vulkan/vulkan.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "frame/arena.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "gpu/kernel.hpp"
#include "gpu/recorder.hpp"
#include "gpu/status.hpp"
#include "grid/push.hpp"
#include "slosh/device.hpp"
#include "slosh/result.hpp"
#include "sph/push.hpp"
#include "support/gpu_fixture.hpp"

using namespace slosh;
using test::GpuFixture;

namespace {

// The solver sweeps' flags words of a W x H grid with its ring (kernels/grid.glsl
// texel_neighbour_sum): bit 0 solid, bits 1-4 the W, E, S, N neighbour solid; the ring and the
// cells beyond it 1 (only interior cells are read).
std::vector<std::uint32_t> sweep_flags(const std::vector<std::uint32_t>& solid, int W, int H) {
    const auto idx = [&](int i, int j) { return std::size_t(i + (W + 2) * j); };
    std::vector<std::uint32_t> f(std::size_t((W + 2) * (H + 2)), 1u);
    for (int j = 1; j <= H; ++j)
        for (int i = 1; i <= W; ++i) {
            const auto s = [&](int a, int b) { return solid[idx(a, b)] != 0; };
            f[idx(i, j)] = (s(i, j) ? 1u : 0u) | (s(i - 1, j) ? 2u : 0u) | (s(i + 1, j) ? 4u : 0u) |
                           (s(i, j - 1) ? 8u : 0u) | (s(i, j + 1) ? 16u : 0u);
        }
    return f;
}

std::vector<std::uint32_t> random_words(std::size_t n, std::uint32_t seed, std::uint32_t below = 0xffffffffu) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::uint32_t> d(0, below - 1);
    std::vector<std::uint32_t> v(n);
    for (auto& x : v) x = d(rng);
    return v;
}

std::vector<std::uint32_t> exclusive_scan(const std::vector<std::uint32_t>& v) {
    std::vector<std::uint32_t> out(v.size());
    std::uint32_t running = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        out[i] = running;
        running += v[i];
    }
    return out;
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// A context a test made itself ends, like the fixture's, with no validation message.
void check_clean(const gpu::Context& ctx) {
    for (const std::string& m : ctx.validation_messages()) UNSCOPED_INFO(m);
    CHECK(ctx.validation_message_count() == 0);
}

// The three prefix-sum kernels as the particle fluid builds them (engine/sph/particle_fluid.cpp).
struct Scan {
    gpu::Kernel blocks, sums, add;
    explicit Scan(gpu::Context& ctx)
        : blocks(ctx, "scan_blocks", sizeof(sph::ScanPush), 256),
          sums(ctx, "scan_sums", sizeof(sph::ScanPush), 1024),
          add(ctx, "scan_add", sizeof(sph::ScanPush), 256) {}
    // Exclusive prefix sum of n words at `src` into `dst`; `block_sums` holds one word per 1024.
    void record(gpu::Recorder& rec, VkDeviceAddress src, VkDeviceAddress dst, VkDeviceAddress block_sums,
                std::uint32_t n) const {
        const std::uint32_t nblocks = (n + 1023) / 1024;
        const sph::ScanPush scan{src, dst, block_sums, n, 0};
        rec.dispatch(blocks, nblocks * 256, 1, scan);
        sph::ScanPush s = scan;
        s.n = nblocks;
        rec.dispatch(sums, 1024, 1, s);
        rec.dispatch(add, n, 1, scan);
    }
};

}  // namespace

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

// --- Buffer ----------------------------------------------------------------------------------

TEST_CASE_METHOD(GpuFixture, "Buffer: upload and download round-trip at offsets in every memory kind", "[gpu][buffer]") {
    const gpu::Memory memory = GENERATE(gpu::Memory::Device, gpu::Memory::Readback, gpu::Memory::Upload);
    INFO("memory kind " << int(memory));
    gpu::Buffer b(*ctx, 4096, memory);
    REQUIRE(b);
    CHECK(b.size() == 4096);
    b.upload(std::vector<std::uint8_t>(4096, 0));
    const std::vector<std::uint32_t> a = random_words(100, 1), c = random_words(37, 2);
    b.upload(a);             // bytes [0, 400)
    b.upload(c, 1000);       // bytes [1000, 1148)
    // Exact: copies of bits.
    CHECK(b.download_as<std::uint32_t>(0, 100) == a);
    CHECK(b.download_as<std::uint32_t>(1000, 37) == c);
    // Around and between them the zeros are untouched.
    const std::vector<std::uint8_t> bytes = b.download_as<std::uint8_t>();
    REQUIRE(bytes.size() == 4096);
    CHECK(std::all_of(bytes.begin() + 400, bytes.begin() + 1000, [](std::uint8_t x) { return x == 0; }));
    CHECK(std::all_of(bytes.begin() + 1148, bytes.end(), [](std::uint8_t x) { return x == 0; }));
    // An offset that is not a multiple of the element size: bytes 1001..1010 are c's bytes 1..10.
    std::uint8_t part[10];
    b.download(part, sizeof(part), 1001);
    CHECK(std::memcmp(part, reinterpret_cast<const std::uint8_t*>(c.data()) + 1, sizeof(part)) == 0);
}

TEST_CASE_METHOD(GpuFixture, "Buffer: Readback and Upload memory is mapped, Device memory is not", "[gpu][buffer]") {
    gpu::Buffer device(*ctx, 256, gpu::Memory::Device);
    gpu::Buffer readback(*ctx, 256, gpu::Memory::Readback);
    gpu::Buffer upload(*ctx, 256, gpu::Memory::Upload);
    CHECK(device.mapped() == nullptr);
    REQUIRE(readback.mapped() != nullptr);
    REQUIRE(upload.mapped() != nullptr);

    // The host writes Upload memory through the mapping; the GPU (a copy) reads what it wrote.
    const std::vector<std::uint32_t> words = random_words(64, 3);
    std::memcpy(upload.mapped(), words.data(), 256);
    CHECK(upload.download_as<std::uint32_t>() == words);

    // The GPU writes Readback memory; after invalidate() the mapping shows it.
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        rec.pass("write");
        rec.fill(readback, 0x5a5a5a5au);
        rec.copy(upload, readback, 64, 0, 128);
        rec.to_host();
    });
    readback.invalidate();
    std::vector<std::uint32_t> seen(64);
    std::memcpy(seen.data(), readback.mapped(), 256);
    for (std::size_t k = 0; k < 64; ++k) {
        INFO("word " << k);
        CHECK(seen[k] == (k >= 32 && k < 48 ? words[k - 32] : 0x5a5a5a5au));
    }
}

TEST_CASE_METHOD(GpuFixture, "Buffer: a move leaves the source empty", "[gpu][buffer]") {
    const gpu::Buffer none;
    CHECK_FALSE(none);
    CHECK(none.size() == 0);
    CHECK(none.address() == 0);

    gpu::Buffer a(*ctx, 512, gpu::Memory::Readback);
    const VkBuffer handle = a.handle();
    const VkDeviceAddress address = a.address();
    void* const mapped = a.mapped();
    REQUIRE(handle != VK_NULL_HANDLE);

    gpu::Buffer b(std::move(a));
    CHECK_FALSE(a);
    CHECK(a.handle() == VK_NULL_HANDLE);
    CHECK(a.address() == 0);
    CHECK(a.size() == 0);
    CHECK(a.mapped() == nullptr);
    CHECK(b.handle() == handle);
    CHECK(b.address() == address);
    CHECK(b.size() == 512);
    CHECK(b.mapped() == mapped);

    gpu::Buffer c(*ctx, 64, gpu::Memory::Device);   // its own buffer is released by the assignment
    c = std::move(b);
    CHECK_FALSE(b);
    CHECK(b.address() == 0);
    CHECK(b.size() == 0);
    CHECK(c.handle() == handle);
    CHECK(c.address() == address);
    CHECK(c.size() == 512);
    // The moved-to buffer works.
    const std::vector<std::uint32_t> words = random_words(128, 4);
    c.upload(words);
    CHECK(c.download_as<std::uint32_t>() == words);
}

TEST_CASE_METHOD(GpuFixture, "Buffer: device addresses are non-zero and the buffers' ranges do not overlap", "[gpu][buffer]") {
    std::vector<gpu::Buffer> buffers;
    const gpu::Memory kinds[] = {gpu::Memory::Device, gpu::Memory::Readback, gpu::Memory::Upload};
    for (int k = 0; k < 9; ++k) buffers.emplace_back(*ctx, std::size_t(64) << k, kinds[k % 3]);
    for (std::size_t i = 0; i < buffers.size(); ++i) {
        CHECK(buffers[i].address() != 0);
        for (std::size_t j = 0; j < i; ++j) {
            INFO("buffers " << j << " and " << i);
            const bool disjoint = buffers[i].address() + buffers[i].size() <= buffers[j].address() ||
                                  buffers[j].address() + buffers[j].size() <= buffers[i].address();
            CHECK(disjoint);
        }
    }
}

// --- Kernel ----------------------------------------------------------------------------------

TEST_CASE_METHOD(GpuFixture, "Kernel: the prefix-sum kernels dispatched through a Recorder give the exclusive scan", "[gpu][kernel]") {
    const Scan scan(*ctx);
    CHECK(scan.blocks.name() == "scan_blocks");
    CHECK(scan.blocks.push_bytes() == sizeof(sph::ScanPush));
    CHECK(scan.sums.local_x() == 1024);
    CHECK(scan.add.local_y() == 1);
    // 3000 values: three 1024-blocks, the last one partial.
    const std::uint32_t n = 3000;
    const std::vector<std::uint32_t> values = random_words(n, 5, 1000);
    gpu::Buffer src(*ctx, n * 4), dst(*ctx, n * 4), sums(*ctx, 4 * 4);
    src.upload(values);
    run([&](gpu::Recorder& rec) { scan.record(rec, src.address(), dst.address(), sums.address(), n); });
    // Exact: integer sums.
    CHECK(dst.download_as<std::uint32_t>() == exclusive_scan(values));
    const std::vector<std::uint32_t> block = sums.download_as<std::uint32_t>(0, 3);
    CHECK(block == (std::vector<std::uint32_t>{0, std::accumulate(values.begin(), values.begin() + 1024, 0u),
                                               std::accumulate(values.begin(), values.begin() + 2048, 0u)}));
    CHECK(first_bad_tag() == gpu::kNoTag);
}

// One Jacobi sweep of kernels/diffuse.comp on a 13 x 7 grid (no multiple of the workgroup)
// with one solid cell inside, for two planes: plane 0 diffuses (c = 0.7), plane 1 does not
// (c < 0: it is set to x0). The workgroup size (ids 0, 1) and the plane count (id 2) are
// specialization constants: without them the shader's defaults (1 x 1, one plane) would write
// only the first few cells, and never plane 1.
TEST_CASE_METHOD(GpuFixture, "Kernel: specialization constants set the workgroup size and the kernel's own constants", "[gpu][kernel]") {
    const int W = 13, H = 7, cells = (W + 2) * (H + 2);
    const auto idx = [&](int i, int j) { return i + (W + 2) * j; };
    std::vector<std::uint32_t> solid(std::size_t(cells), 0);
    for (int j = 0; j <= H + 1; ++j)
        for (int i = 0; i <= W + 1; ++i)
            if (i == 0 || j == 0 || i == W + 1 || j == H + 1) solid[std::size_t(idx(i, j))] = 1;
    solid[std::size_t(idx(5, 3))] = 1;
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    std::vector<float> x_in(2 * std::size_t(cells)), x0(2 * std::size_t(cells));
    for (auto& v : x_in) v = d(rng);
    for (auto& v : x0) v = d(rng);
    const float sentinel = -7.0f, c0 = 0.7f;

    const std::vector<std::uint32_t> flags = sweep_flags(solid, W, H);
    gpu::Buffer solid_b(*ctx, solid.size() * 4), in_b(*ctx, x_in.size() * 4), x0_b(*ctx, x0.size() * 4),
        out_b(*ctx, x_in.size() * 4), flags_b(*ctx, flags.size() * 4);
    solid_b.upload(solid);
    flags_b.upload(flags);
    in_b.upload(x_in);
    x0_b.upload(x0);
    auto sweep = [&](const gpu::Kernel& k) {
        out_b.upload(std::vector<float>(x_in.size(), sentinel));
        run([&](gpu::Recorder& rec) {
            grid::DiffusePush p{};
            p.g = {solid_b.address(), rec.status(), W, H, 1.0f / 13.0f, rec.tag()};
            p.parity = grid::kJacobi;
            p.c[0] = c0;
            p.c[1] = -1.0f;
            rec.texels(k, {&out_b, &in_b, &x0_b, &flags_b});
            rec.dispatch(k, std::uint32_t(W), std::uint32_t(H), p);
        });
        return out_b.download_as<float>();
    };
    // The CPU sweep (docs/kernels.md "diffuse"): x = (c x0 + sum of the 4 neighbours) / (c + 4),
    // a solid neighbour standing in with the cell's own value (scalar plane).
    auto expected = [&](int plane, int i, int j) -> float {
        const std::size_t base = std::size_t(plane) * std::size_t(cells);
        const int c = idx(i, j);
        if (plane == 1) return x0[base + std::size_t(c)];
        const float xc = x_in[base + std::size_t(c)];
        float sum = 0;
        for (int n : {c - 1, c + 1, c - (W + 2), c + (W + 2)}) sum += solid[std::size_t(n)] ? xc : x_in[base + std::size_t(n)];
        return (c0 * x0[base + std::size_t(c)] + sum) / (c0 + 4.0f);
    };

    using T = gpu::Buffer::Texel;
    const std::vector<T> texels{T::Float, T::Float, T::Float, T::Uint};
    const gpu::Kernel two(*ctx, "diffuse", sizeof(grid::DiffusePush), 8, 8, {2u, grid::kScalar}, texels);
    const gpu::Kernel one(*ctx, "diffuse", sizeof(grid::DiffusePush), 4, 2, {1u, grid::kScalar}, texels);
    CHECK(two.local_x() == 8);
    CHECK(one.local_y() == 2);
    const std::vector<float> out2 = sweep(two), out1 = sweep(one);
    int wrong2 = 0, wrong1 = 0;
    double worst = 0;
    for (int plane = 0; plane < 2; ++plane)
        for (int j = 0; j <= H + 1; ++j)
            for (int i = 0; i <= W + 1; ++i) {
                const std::size_t k = std::size_t(plane) * std::size_t(cells) + std::size_t(idx(i, j));
                if (solid[std::size_t(idx(i, j))]) {   // never written
                    wrong2 += out2[k] != sentinel;
                    wrong1 += out1[k] != sentinel;
                    continue;
                }
                const float e = expected(plane, i, j);
                // The GPU may fuse or reorder the float sums: 1e-6 of values in [0, 1].
                const double d2 = std::abs(double(out2[k]) - double(e));
                worst = std::max(worst, d2);
                wrong2 += d2 > 1e-6;
                if (plane == 0) wrong1 += std::abs(double(out1[k]) - double(e)) > 1e-6;
                else wrong1 += out1[k] != sentinel;   // one plane: plane 1 is not touched
            }
    INFO("worst |gpu - cpu| " << worst);
    CHECK(wrong2 == 0);
    CHECK(wrong1 == 0);
    CHECK(first_bad_tag() == gpu::kNoTag);
}

// The Jacobi sweeps two cells a texel (diffuse_pairs, pressure_pairs: kernels/grid.glsl
// GRID_PAIRS; GridFluid takes them on an even width) against the one-cell sweeps they stand in
// for: every word of the output bit for bit, so the cells a sweep does not write (solid, the
// ring) keep what the output held. A 14 x 7 grid with a solid pair, a solid left cell and a
// solid right cell of a pair; the u and v planes (their reflected ghosts), a plane that does not
// diffuse, the MAC faces' per-plane flags; the pressure sweep, and its carrying sweep (STOP 2)
// with the solve converged and not.
TEST_CASE_METHOD(GpuFixture, "the pair sweeps write what the one-cell sweeps write to the bit", "[gpu][kernel][grid]") {
    // lavapipe and the desktop drivers have R32G32 storage texel buffers; GridFluid falls back
    // to the one-cell sweeps where a device has not.
    REQUIRE(ctx->pair_texels());
    const int W = 14, H = 7, S = W + 2, cells = S * (H + 2);
    const auto idx = [&](int i, int j) { return i + S * j; };
    std::vector<std::uint32_t> solid(std::size_t(cells), 0);
    for (int j = 0; j <= H + 1; ++j)
        for (int i = 0; i <= W + 1; ++i)
            if (i == 0 || j == 0 || i == W + 1 || j == H + 1) solid[std::size_t(idx(i, j))] = 1;
    for (auto [i, j] : {std::pair{4, 3}, {5, 3}, {7, 5}, {10, 2}}) solid[std::size_t(idx(i, j))] = 1;
    const std::vector<std::uint32_t> flags = sweep_flags(solid, W, H);
    std::vector<std::uint32_t> faces = flags, more = solid;   // MAC: plane 1 has one more solid face
    more[std::size_t(idx(8, 4))] = 1;
    const std::vector<std::uint32_t> flags1 = sweep_flags(more, W, H);
    faces.insert(faces.end(), flags1.begin(), flags1.end());
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    std::vector<float> x_in(2 * std::size_t(cells)), x0(x_in.size()), before(x_in.size());
    for (auto* v : {&x_in, &x0, &before})
        for (float& x : *v) x = d(rng);
    gpu::Buffer solid_b(*ctx, solid.size() * 4), flags_b(*ctx, flags.size() * 4), faces_b(*ctx, faces.size() * 4),
        in_b(*ctx, x_in.size() * 4), x0_b(*ctx, x0.size() * 4), out_b(*ctx, x_in.size() * 4), control(*ctx, 16);
    solid_b.upload(solid);
    flags_b.upload(flags);
    faces_b.upload(faces);
    in_b.upload(x_in);
    x0_b.upload(x0);
    using T = gpu::Buffer::Texel;
    const std::vector<T> one_texels{T::Float, T::Float, T::Float, T::Uint}, pair_texels{T::Float2, T::Float2, T::Float2, T::Uint2};
    const grid::GridHeader header{solid_b.address(), status.address(), W, H, 1.0f / 14.0f, 0};
    // One sweep of kernel `k` over `tx` x H from the same output contents.
    auto sweep = [&](const gpu::Kernel& k, const gpu::Buffer& f, std::uint32_t tx, const auto& push) {
        out_b.upload(before);
        run([&](gpu::Recorder& rec) {
            rec.texels(k, {&out_b, &in_b, &x0_b, &f});
            rec.dispatch(k, tx, std::uint32_t(H), push);
        });
        return out_b.download_as<float>();
    };
    const std::uint32_t pairs = std::uint32_t(S / 2);
    struct Diffusion {
        const char* what;
        std::uint32_t kinds, face_flags;
        float c1;
    };
    for (const Diffusion& c : {Diffusion{"u and v", grid::kU | (grid::kV << 2), 0u, 0.7f},
                               Diffusion{"a plane that does not diffuse", grid::kScalar, 0u, -1.0f},
                               Diffusion{"MAC faces", grid::kScalar, 1u, 0.3f}}) {
        INFO("diffuse: " << c.what);
        const std::vector<std::uint32_t> constants{2u, c.kinds, c.face_flags, 0u, 1u};   // checking
        const gpu::Kernel one(*ctx, "diffuse", sizeof(grid::DiffusePush), 16, 16, constants, one_texels);
        const gpu::Kernel two(*ctx, "diffuse_pairs", sizeof(grid::DiffusePush), 16, 16, constants, pair_texels);
        grid::DiffusePush p{};
        p.g = header;
        p.parity = grid::kJacobi;
        p.c[0] = 0.7f;
        p.c[1] = c.c1;
        const gpu::Buffer& f = c.face_flags ? faces_b : flags_b;
        const std::vector<float> a = sweep(one, f, std::uint32_t(W), p), b = sweep(two, f, pairs, p);
        CHECK(std::memcmp(a.data(), b.data(), a.size() * 4) == 0);
        CHECK(a != before);   // the sweep wrote
    }
    for (std::uint32_t converged : {0u, 1u})
        for (std::uint32_t stop : {0u, 2u}) {
            if (stop == 0 && converged) continue;
            INFO("pressure: STOP " << stop << ", converged " << converged);
            control.upload(std::vector<std::uint32_t>{converged, 0u, 0u, 0u});
            const std::vector<std::uint32_t> constants{0u, stop, 1u};   // checking
            const gpu::Kernel one(*ctx, "pressure", sizeof(grid::PressurePush), 16, 16, constants, one_texels);
            const gpu::Kernel two(*ctx, "pressure_pairs", sizeof(grid::PressurePush), 16, 16, constants, pair_texels);
            const grid::PressurePush p{header, grid::kJacobi, 0, control.address()};
            const std::vector<float> a = sweep(one, flags_b, std::uint32_t(W), p), b = sweep(two, flags_b, pairs, p);
            CHECK(std::memcmp(a.data(), b.data(), a.size() * 4) == 0);
            CHECK(a != before);
        }
    CHECK(first_bad_tag() == gpu::kNoTag);
}

// A kernel's texel buffers are pushed descriptors, binding by binding (gpu/kernel.hpp): a
// count other than the kernel's is an engine bug, refused before anything is recorded, and
// every buffer gets one view per format, kept.
TEST_CASE_METHOD(GpuFixture, "Recorder: texel buffers are refused in a count other than the kernel's", "[gpu][kernel]") {
    using T = gpu::Buffer::Texel;
    const gpu::Kernel k(*ctx, "diffuse", sizeof(grid::DiffusePush), 8, 8, {1u, grid::kScalar},
                        {T::Float, T::Float, T::Float, T::Uint});
    gpu::Buffer a(*ctx, 64);
    CHECK(k.texels().size() == 4);
    bool refused = false;
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        try {
            rec.texels(k, {&a, &a, &a});
        } catch (const std::logic_error&) {
            refused = true;
        }
    });
    CHECK(refused);
    gpu::Recorder dry = gpu::Recorder::dry();
    CHECK_THROWS_AS(dry.texels(k, {&a}), std::logic_error);
    CHECK(a.texel_view(T::Float) == a.texel_view(T::Float));
    CHECK(a.texel_view(T::Float) != a.texel_view(T::Uint));
    CHECK(ctx->validation_message_count() == 0);
}

// --- Recorder --------------------------------------------------------------------------------

namespace {

// A pass sequence recorded the same way into a real and a dry recorder.
void record_sequence(gpu::Recorder& rec, const Scan& scan, const gpu::Buffer& words, const gpu::Buffer& out,
                     const gpu::Buffer& sums) {
    rec.pass("first", 0);
    scan.record(rec, words.address(), out.address(), sums.address(), 64);   // 3 dispatches
    rec.pass("second", 1);
    rec.fill(out, 0);
    rec.dispatch(scan.add, 64, 1, sph::ScanPush{0, out.address(), sums.address(), 64, 0});
    rec.dispatch(scan.add, 0, 1, sph::ScanPush{});   // no threads: nothing recorded, not counted
    rec.pass("third", 1);
}

}  // namespace

TEST_CASE_METHOD(GpuFixture, "Recorder: passes and tags count up and dispatches are counted per pass", "[gpu][recorder]") {
    const Scan scan(*ctx);
    gpu::Buffer words(*ctx, 256), out(*ctx, 256), sums(*ctx, 16);
    words.upload(random_words(64, 7, 100));
    std::vector<gpu::PassMark> passes;
    std::vector<std::uint32_t> tags;
    std::uint32_t dispatches = 0;
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        CHECK_FALSE(rec.dry_run());
        CHECK(rec.command_buffer() == cmd);
        CHECK(rec.status() == status.address());
        rec.pass("a");
        tags.push_back(rec.tag());
        rec.pass("b", 3);
        tags.push_back(rec.tag());
        record_sequence(rec, scan, words, out, sums);
        tags.push_back(rec.tag());
        rec.to_host();
        passes = rec.passes();
        dispatches = rec.dispatch_count();
    });
    CHECK(tags == std::vector<std::uint32_t>{0, 1, 4});   // a pass's tag is its sequence number
    REQUIRE(passes.size() == 5);
    const char* names[] = {"a", "b", "first", "second", "third"};
    const int steps[] = {0, 3, 0, 1, 1};
    const std::uint32_t counts[] = {0, 0, 3, 1, 0};
    for (std::size_t k = 0; k < 5; ++k) {
        INFO("pass " << k);
        CHECK(passes[k].name == names[k]);
        CHECK(passes[k].step == steps[k]);
        CHECK(passes[k].dispatches == counts[k]);
    }
    CHECK(dispatches == 4);
    CHECK(first_bad_tag() == gpu::kNoTag);
}

TEST_CASE_METHOD(GpuFixture, "Recorder: tag() outside any pass is a std::logic_error", "[gpu][recorder]") {
    gpu::Recorder dry = gpu::Recorder::dry();
    CHECK_THROWS_AS(dry.tag(), std::logic_error);
    dry.pass("p");
    CHECK_NOTHROW(dry.tag());
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        CHECK_THROWS_AS(rec.tag(), std::logic_error);
        rec.pass("p");
        CHECK(rec.tag() == 0);
    });
}

TEST_CASE_METHOD(GpuFixture, "Recorder: a dry recorder records the passes and dispatch counts but no command", "[gpu][recorder]") {
    const Scan scan(*ctx);
    gpu::Buffer words(*ctx, 256), out(*ctx, 256), sums(*ctx, 16);
    words.upload(random_words(64, 8, 100));
    const std::vector<std::uint32_t> before = random_words(64, 9);
    out.upload(before);

    gpu::Recorder dry = gpu::Recorder::dry();
    CHECK(dry.dry_run());
    CHECK(dry.command_buffer() == VK_NULL_HANDLE);
    CHECK(dry.status() == 0);
    record_sequence(dry, scan, words, out, sums);
    const std::uint32_t one = 1;
    dry.fill(out, 0, 64, 0xffffffffu);
    dry.update(out, &one, 4, 8);
    dry.copy(words, out, 64);
    dry.to_host();
    dry.finish();
    CHECK(dry.timestamps_written() == 0);
    // Nothing reached the GPU: the buffer the commands name is as it was.
    CHECK(out.download_as<std::uint32_t>() == before);

    // The same sequence recorded for real gives the same passes: what pass lists derived from
    // dry recordings rely on.
    std::vector<gpu::PassMark> real;
    std::uint32_t real_dispatches = 0;
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        record_sequence(rec, scan, words, out, sums);
        rec.to_host();
        real = rec.passes();
        real_dispatches = rec.dispatch_count();
    });
    REQUIRE(dry.passes().size() == real.size());
    for (std::size_t k = 0; k < real.size(); ++k) {
        INFO("pass " << k);
        CHECK(dry.passes()[k].name == real[k].name);
        CHECK(dry.passes()[k].step == real[k].step);
        CHECK(dry.passes()[k].dispatches == real[k].dispatches);
    }
    CHECK(dry.dispatch_count() == real_dispatches);
    CHECK(real_dispatches == 4);
}

TEST_CASE_METHOD(GpuFixture, "Recorder: fill, update and copy write at their offsets", "[gpu][recorder]") {
    std::vector<std::uint8_t> a(256), b(256, 0);
    std::iota(a.begin(), a.end(), std::uint8_t(0));
    gpu::Buffer ga(*ctx, 256), gb(*ctx, 256, gpu::Memory::Readback);
    ga.upload(a);
    gb.upload(b);
    const std::uint32_t words[3] = {0x01020304u, 0xa0b0c0d0u, 7u};
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());
        rec.pass("edit");
        rec.fill(gb, 0x11111111u);                  // all of b
        rec.fill(ga, 16, 32, 0xdeadbeefu);          // a[16, 48)
        rec.update(ga, words, sizeof(words), 100);  // a[100, 112)
        rec.copy(ga, gb, 40, 8, 200);               // b[200, 240) = a[8, 48), after the fill
        rec.fill(ga, 0, 0, 0x7u);                   // zero bytes: nothing
        rec.copy(ga, gb, 0);                        // likewise
        rec.to_host();
    });
    // The same edits on the host, in the same order.
    const std::uint32_t beef = 0xdeadbeefu;
    for (std::size_t k = 16; k < 48; k += 4) std::memcpy(&a[k], &beef, 4);
    std::memcpy(&a[100], words, sizeof(words));
    std::fill(b.begin(), b.end(), std::uint8_t(0x11));
    std::copy(a.begin() + 8, a.begin() + 48, b.begin() + 200);
    // Exact: transfers copy bits.
    CHECK(ga.download_as<std::uint8_t>() == a);
    CHECK(gb.download_as<std::uint8_t>() == b);
}

TEST_CASE_METHOD(GpuFixture, "Recorder: with a TimestampPool each pass opens with a timestamp and finish() closes", "[gpu][recorder]") {
    const Scan scan(*ctx);
    gpu::Buffer words(*ctx, 4 * 4096), out(*ctx, 4 * 4096), sums(*ctx, 16);
    words.upload(random_words(4096, 10, 100));
    gpu::TimestampPool pool(*ctx, 8), small(*ctx, 2);
    CHECK(pool.capacity() == 8);
    std::uint32_t written = 0, written_small = 0, written_none = 0;
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address(), &pool);
        rec.pass("scan");
        scan.record(rec, words.address(), out.address(), sums.address(), 4096);
        rec.pass("again");
        scan.record(rec, out.address(), words.address(), sums.address(), 4096);
        rec.finish();
        written = rec.timestamps_written();
    });
    ctx->run_now([&](VkCommandBuffer cmd) {
        // More stamps than the pool holds: the ones past its capacity are not written.
        gpu::Recorder rec(cmd, status.address(), &small);
        for (int k = 0; k < 3; ++k) rec.pass("p");
        rec.finish();
        written_small = rec.timestamps_written();
    });
    ctx->run_now([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(cmd, status.address());   // no pool: no profiling
        rec.pass("p");
        rec.finish();
        written_none = rec.timestamps_written();
    });
    CHECK(written == 3);   // two passes and the close
    CHECK(written_small == 2);
    CHECK(written_none == 0);
    const std::vector<double> ns = pool.read(3);
    REQUIRE(ns.size() == 3);
    INFO("timestamps (ns from the first): " << ns[0] << " " << ns[1] << " " << ns[2]);
    CHECK(ns[0] == 0.0);
    CHECK(ns[1] >= ns[0]);   // passes run in order on one queue
    CHECK(ns[2] >= ns[1]);
    CHECK(ns[2] > 0.0);      // two passes of real work take some time
    CHECK(small.read(2).size() == 2);
}

// --- device choice ---------------------------------------------------------------------------

TEST_CASE("device choice: list_devices() lists the devices in order, at least one usable", "[gpu][device]") {
    const auto devices = list_devices();
    REQUIRE(devices);
    REQUIRE_FALSE(devices->empty());
    int usable = 0;
    for (std::size_t k = 0; k < devices->size(); ++k) {
        const DeviceInfo& d = (*devices)[k];
        INFO("device " << k << ": " << d.name << " (" << d.type << ", " << d.refusal << ")");
        CHECK(d.index == int(k));
        CHECK_FALSE(d.name.empty());
        CHECK(d.usable == d.refusal.empty());
        usable += d.usable;
    }
    CHECK(usable >= 1);
    // With no --device the context takes a usable one, the same as listed.
    auto ctx = gpu::Context::create({"", true});
    REQUIRE(ctx);
    const DeviceInfo& chosen = (*ctx)->info();
    REQUIRE(chosen.index >= 0);
    REQUIRE(std::size_t(chosen.index) < devices->size());
    CHECK(chosen.usable);
    CHECK(chosen.name == (*devices)[std::size_t(chosen.index)].name);
    check_clean(**ctx);
}

TEST_CASE("device choice: --device by index picks that device, past the end none", "[gpu][device]") {
    const auto devices = list_devices();
    REQUIRE(devices);
    REQUIRE_FALSE(devices->empty());
    const DeviceInfo& first = devices->front();
    auto ctx = gpu::Context::create({"0", true});
    if (first.usable) {
        REQUIRE(ctx);
        CHECK((*ctx)->info().index == 0);
        CHECK((*ctx)->info().name == first.name);
        check_clean(**ctx);
    } else {
        // Device 0 exists but cannot run slosh: refused with the reason, not replaced by another.
        REQUIRE_FALSE(ctx);
        CHECK(ctx.kind() == ErrorKind::NoDevice);
        CHECK(ctx.error().find("cannot run slosh: " + first.refusal) != std::string::npos);
    }
    const std::string past = std::to_string(devices->size());
    auto none = gpu::Context::create({past, true});
    REQUIRE_FALSE(none);
    CHECK(none.kind() == ErrorKind::NoDevice);
    CHECK(none.error().find("--device " + past + ": no such device") != std::string::npos);
}

TEST_CASE("device choice: --device by part of the name, in any case", "[gpu][device]") {
    const auto devices = list_devices();
    REQUIRE(devices);
    const auto usable = std::find_if(devices->begin(), devices->end(), [](const DeviceInfo& d) { return d.usable; });
    REQUIRE(usable != devices->end());
    // The first word of its name, upper-cased (lavapipe: "LLVMPIPE" of "llvmpipe (LLVM ...)").
    const std::string part = upper(usable->name.substr(0, usable->name.find(' ')));
    REQUIRE_FALSE(part.empty());
    // The first device whose name contains it is the one meant.
    const auto expected = std::find_if(devices->begin(), devices->end(), [&](const DeviceInfo& d) {
        return lower(d.name).find(lower(part)) != std::string::npos;
    });
    REQUIRE(expected != devices->end());
    INFO("--device " << part << " should pick [" << expected->index << "] " << expected->name);
    auto ctx = gpu::Context::create({part, true});
    if (expected->usable) {
        REQUIRE(ctx);
        CHECK((*ctx)->info().index == expected->index);
        CHECK((*ctx)->info().name == expected->name);
        check_clean(**ctx);
    } else {
        REQUIRE_FALSE(ctx);
        CHECK(ctx.kind() == ErrorKind::NoDevice);
        CHECK(ctx.error().find("cannot run slosh") != std::string::npos);
    }
}

TEST_CASE("device choice: a name matching no device is refused as NoDevice, listing the devices", "[gpu][device]") {
    const auto devices = list_devices();
    REQUIRE(devices);
    const std::string wanted = "no-such-gpu-7f3a";
    auto ctx = gpu::Context::create({wanted, true});
    REQUIRE_FALSE(ctx);
    INFO(ctx.error());
    CHECK(ctx.kind() == ErrorKind::NoDevice);
    CHECK(to_string(ctx.kind()) == "no device");
    CHECK(ctx.error().find("--device " + wanted + ": no such device; allowed: ") != std::string::npos);
    for (const DeviceInfo& d : *devices)
        CHECK(ctx.error().find(std::to_string(d.index) + " (" + d.name + ")") != std::string::npos);
}

// --- the frame pipeline's host arena ---------------------------------------------------------

TEST_CASE_METHOD(GpuFixture, "HostArena: allocations are 16-aligned and distinct, survive growth mid-frame, and reset reuses them", "[gpu][arena]") {
    frame::HostArena arena(*ctx, gpu::Memory::Upload);
    CHECK(arena.capacity() == 0);   // nothing until the first allocation
    const std::size_t sizes[] = {1, 7, 16, 33, 100};
    std::vector<frame::Span> spans;
    for (std::size_t bytes : sizes) spans.push_back(arena.allocate(bytes));
    const std::size_t first_capacity = arena.capacity();
    REQUIRE(first_capacity >= 160);
    for (std::size_t k = 0; k < spans.size(); ++k) {
        const frame::Span& s = spans[k];
        INFO("span " << k);
        REQUIRE(s);
        CHECK(s.bytes == sizes[k]);
        CHECK(s.offset % 16 == 0);
        CHECK(s.address % 16 == 0);
        CHECK(reinterpret_cast<std::uintptr_t>(s.host) % 16 == 0);
        // The host pointer and the address are the same place of the same buffer.
        CHECK(s.host == static_cast<std::byte*>(s.buffer->mapped()) + s.offset);
        CHECK(s.address == s.buffer->address() + s.offset);
        for (std::size_t j = 0; j < k; ++j) CHECK(spans[j].offset + spans[j].bytes <= s.offset);   // in order, disjoint
        std::memset(s.host, int(0x10 + k), s.bytes);
    }
    // 100 bytes of words the GPU will read back after the arena has grown.
    const std::vector<std::uint32_t> words = random_words(25, 11, 1000);
    std::memcpy(spans[4].host, words.data(), 100);

    // Growth mid-frame: a span larger than what is left.
    const frame::Span big = arena.allocate(3 * first_capacity);
    REQUIRE(big);
    CHECK(arena.capacity() >= 3 * first_capacity);
    CHECK(big.offset % 16 == 0);
    CHECK(big.address == big.buffer->address() + big.offset);
    CHECK((big.address + big.bytes <= spans[0].address || spans[4].address + spans[4].bytes <= big.address));
    std::memset(big.host, 0x77, big.bytes);
    // The earlier spans still hold what was written, for the host, and still name the buffer
    // they were cut from (so a copy or fill through span.buffer hits the right memory) ...
    for (std::size_t k = 0; k < 4; ++k) {
        INFO("span " << k);
        CHECK(spans[k].address == spans[k].buffer->address() + spans[k].offset);
        CHECK(spans[k].host == static_cast<std::byte*>(spans[k].buffer->mapped()) + spans[k].offset);
        CHECK(std::all_of(spans[k].host, spans[k].host + spans[k].bytes,
                          [&](std::byte b) { return b == std::byte(0x10 + k); }));
    }
    // ... and for the GPU at their device addresses (a scan reading span 4 as its source).
    const Scan scan(*ctx);
    gpu::Buffer out(*ctx, 100), sums(*ctx, 16);
    run([&](gpu::Recorder& rec) { scan.record(rec, spans[4].address, out.address(), sums.address(), 25); });
    CHECK(out.download_as<std::uint32_t>() == exclusive_scan(words));

    // The frame retires: the next one with the same allocations fits without growing, from
    // the start of one buffer; the one after that gets the very same memory.
    arena.reset();
    const std::size_t capacity = arena.capacity();
    CHECK(capacity >= first_capacity + 3 * first_capacity);
    std::vector<frame::Span> again;
    for (int frame = 0; frame < 2; ++frame) {
        std::vector<frame::Span> now;
        for (std::size_t bytes : sizes) now.push_back(arena.allocate(bytes));
        now.push_back(arena.allocate(3 * first_capacity));
        CHECK(arena.capacity() == capacity);
        CHECK(now.front().offset == 0);
        for (const frame::Span& s : now) {
            CHECK(s.buffer == now.front().buffer);
            CHECK(s.address == s.buffer->address() + s.offset);
        }
        if (frame == 1)
            for (std::size_t k = 0; k < now.size(); ++k) {
                INFO("span " << k);
                CHECK(now[k].host == again[k].host);
                CHECK(now[k].address == again[k].address);
            }
        again = now;
        arena.reset();
    }
}

TEST_CASE_METHOD(GpuFixture, "HostArena: the host reads what the GPU wrote into a readback span", "[gpu][arena]") {
    frame::HostArena arena(*ctx, gpu::Memory::Readback);
    const frame::Span head = arena.allocate(20), span = arena.allocate(64);
    REQUIRE(span.buffer == head.buffer);
    std::memset(span.host, 0, 64);
    run([&](gpu::Recorder& rec) { rec.fill(*span.buffer, span.offset, 64, 0xabcd1234u); });
    arena.invalidate();
    std::vector<std::uint32_t> seen(16);
    std::memcpy(seen.data(), span.host, 64);
    CHECK(seen == std::vector<std::uint32_t>(16, 0xabcd1234u));
}
