#include "frame/pipeline.hpp"

#include <algorithm>
#include <cstring>
#include <map>

#include "gpu/context.hpp"
#include "gpu/status.hpp"
#include "render/compositor.hpp"

namespace slosh::frame {

namespace {

constexpr std::uint32_t kMaxTimestamps = 4096;

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::size_t align_up(std::size_t n) { return (n + gpu::kStatusAlign - 1) / gpu::kStatusAlign * gpu::kStatusAlign; }

}  // namespace

struct Pipeline::Slot {
    explicit Slot(gpu::Context& ctx) : uploads(ctx, gpu::Memory::Upload), readbacks(ctx, gpu::Memory::Readback) {}
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool in_flight = false;
    gpu::Buffer status;
    gpu::Buffer image, image_readback;
    gpu::Buffer layer, layer_readback;   // the obstacle layer (PipelineOptions::obstacle_layer)
    std::unique_ptr<gpu::TimestampPool> timestamps;
    HostArena uploads, readbacks;
    std::vector<gpu::PassMark> passes;
    std::uint32_t stamps = 0, dispatches = 0;
    int frame = 0;
    long first_step = 0;
    bool rendered = false;
};

Pipeline::Pipeline(gpu::Context& ctx, std::vector<System*> systems, const PipelineOptions& options)
    : ctx_(ctx), systems_(std::move(systems)), options_(options) {
    std::size_t offset = sizeof(gpu::StatusHeader);
    for (const System* s : systems_) {
        region_offset_.push_back(offset);
        offset = align_up(offset + s->status_bytes());
    }
    status_bytes_ = offset;
    for (int k = 0; k < kFramesInFlight; ++k) {
        auto s = std::make_unique<Slot>(ctx);
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = ctx.pool();
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        SLOSH_VK(vkAllocateCommandBuffers(ctx.device(), &ai, &s->cmd));
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        SLOSH_VK(vkCreateFence(ctx.device(), &fi, nullptr, &s->fence));
        s->status = gpu::Buffer(ctx, status_bytes_, gpu::Memory::Readback);
        if (options.profile) s->timestamps = std::make_unique<gpu::TimestampPool>(ctx, kMaxTimestamps);
        slots_.push_back(std::move(s));
    }
}

Pipeline::~Pipeline() {
    vkDeviceWaitIdle(ctx_.device());
    for (auto& s : slots_) {
        if (s->fence) vkDestroyFence(ctx_.device(), s->fence, nullptr);
        if (s->cmd) vkFreeCommandBuffers(ctx_.device(), ctx_.pool(), 1, &s->cmd);
    }
}

void Pipeline::harvest(Slot& s) {
    SLOSH_VK(vkWaitForFences(ctx_.device(), 1, &s.fence, VK_TRUE, UINT64_MAX));
    ++fence_waits_;
    s.in_flight = false;
    s.status.invalidate();
    const auto* words = static_cast<const std::byte*>(s.status.mapped());
    gpu::StatusHeader header;
    std::memcpy(&header, words, sizeof(header));
    // A non-finite value outranks the rest: it is the harder failure. Of the finite ones (an
    // unstable step, an overflowing neighbour list, the energy and speed monitor), the first
    // pass that flagged one.
    if (!blowup_ && header.non_finite()) {
        const gpu::PassMark& p = s.passes.at(header.first_tag);
        blowup_ = Blowup{Blowup::Kind::NonFinite, s.frame, int(s.first_step + p.step), std::string(p.name), header.count};
    } else if (!blowup_ && (header.unstable() || header.overflow() || header.monitored())) {
        const std::uint32_t first = std::min({header.unstable_tag, header.overflow_tag, header.monitor_tag});
        const gpu::PassMark& p = s.passes.at(first);
        Blowup b{Blowup::Kind::Cfl, s.frame, int(s.first_step + p.step), std::string(p.name), header.unstable_count};
        if (first == header.overflow_tag && first != header.unstable_tag) {
            b.kind = Blowup::Kind::Neighbours;
            b.values = header.overflow_count;
        } else if (first == header.monitor_tag && first != header.unstable_tag) {
            float value, bound;
            std::memcpy(&value, &header.monitor_value, 4);
            std::memcpy(&bound, &header.monitor_bound, 4);
            b.kind = header.monitor_what == 2 ? Blowup::Kind::Speed : Blowup::Kind::Energy;
            b.values = 1;
            b.value = value;
            b.bound = bound;
        }
        blowup_ = b;
    }
    if (blowup_) return;   // no frame after a blow-up is delivered
    s.readbacks.invalidate();
    for (std::size_t k = 0; k < systems_.size(); ++k) systems_[k]->harvest({s.frame, words + region_offset_[k]});
    if (s.timestamps) collect_profile(s);
    if (s.rendered) {
        s.image_readback.invalidate();
        Image img{s.frame, options_.width, options_.height,
                  std::vector<std::uint8_t>(std::size_t(options_.width) * std::size_t(options_.height) * 4)};
        std::memcpy(img.rgba.data(), s.image_readback.mapped(), img.rgba.size());
        if (options_.obstacle_layer) {
            s.layer_readback.invalidate();
            img.obstacles.resize(img.rgba.size());
            std::memcpy(img.obstacles.data(), s.layer_readback.mapped(), img.obstacles.size());
        }
        ready_.push_back(std::move(img));
    }
}

void Pipeline::collect_profile(const Slot& s) {
    const std::vector<double> ns = s.timestamps->read(s.stamps);
    std::map<std::string, std::pair<double, double>> frame;   // ms, dispatches
    for (std::size_t k = 0; k < s.passes.size() && k + 1 < ns.size(); ++k) {
        const std::string name(s.passes[k].name);
        if (std::find(pass_order_.begin(), pass_order_.end(), name) == pass_order_.end()) {
            pass_order_.push_back(name);
            pass_ms_.emplace_back();
            pass_dispatches_.emplace_back();
            pass_frames_.emplace_back();
        }
        frame[name].first += (ns[k + 1] - ns[k]) * 1e-6;
        frame[name].second += s.passes[k].dispatches;
    }
    for (std::size_t k = 0; k < pass_order_.size(); ++k)
        if (auto it = frame.find(pass_order_[k]); it != frame.end()) {
            pass_ms_[k].push_back(it->second.first);
            pass_dispatches_[k].push_back(it->second.second);
            pass_frames_[k].push_back(int(frame_gpu_ms_.size()));
        }
    frame_gpu_ms_.push_back(ns.empty() ? 0 : ns.back() * 1e-6);
    frame_dispatches_.push_back(s.dispatches);
}

void Pipeline::retire_oldest() {
    const int k = order_.front();
    order_.pop_front();
    harvest(*slots_[std::size_t(k)]);
}

bool Pipeline::advance(bool render) {
    if (blowup_) return false;
    const int k = frames_ % kFramesInFlight;
    Slot& s = *slots_[std::size_t(k)];
    prepare();
    if (blowup_) return false;
    s.uploads.reset();
    s.readbacks.reset();

    SLOSH_VK(vkResetFences(ctx_.device(), 1, &s.fence));
    SLOSH_VK(vkResetCommandBuffer(s.cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    SLOSH_VK(vkBeginCommandBuffer(s.cmd, &bi));
    gpu::Recorder rec(s.cmd, s.status.address(), s.timestamps.get());
    const gpu::StatusHeader clear;
    rec.update(s.status, &clear, sizeof(clear));
    rec.fill(s.status, sizeof(clear), status_bytes_ - sizeof(clear), 0);

    s.frame = frames_;
    s.first_step = steps_;
    const int steps = steps_per_frame();
    for (int k2 = 0; k2 < steps; ++k2) {
        const Step step{k2, steps_, time(), step_dt(), refinement_};
        for (std::size_t i = 0; i < systems_.size(); ++i) {
            FrameContext frame{rec, frames_, s.status.address() + region_offset_[i], &s.uploads, &s.readbacks};
            systems_[i]->record_step(frame, step);
        }
        ++steps_;
    }
    for (std::size_t i = 0; i < systems_.size(); ++i) {
        FrameContext frame{rec, frames_, s.status.address() + region_offset_[i], &s.uploads, &s.readbacks};
        systems_[i]->record_frame_end(frame);
    }
    s.rendered = render;
    if (render) {
        if (!s.image) {
            const std::size_t bytes = std::size_t(options_.width) * std::size_t(options_.height) * 4;
            s.image = gpu::Buffer(ctx_, bytes);
            s.image_readback = gpu::Buffer(ctx_, bytes, gpu::Memory::Readback);
        }
        render::composite(rec, systems_, s.image, options_.width, options_.height, options_.background, options_.style,
                          steps - 1);
        rec.pass("readback", steps - 1);
        rec.copy(s.image, s.image_readback, s.image.size());
        if (options_.obstacle_layer) {
            if (!s.layer) {
                s.layer = gpu::Buffer(ctx_, s.image.size());
                s.layer_readback = gpu::Buffer(ctx_, s.image.size(), gpu::Memory::Readback);
            }
            render::composite(rec, systems_, s.layer, options_.width, options_.height, 0,
                              render::kTransparent | render::kObstaclesOnly, steps - 1);
            rec.pass("readback", steps - 1);
            rec.copy(s.layer, s.layer_readback, s.layer.size());
        }
    }
    rec.to_host();
    rec.finish();
    SLOSH_VK(vkEndCommandBuffer(s.cmd));
    s.passes = rec.passes();
    s.stamps = rec.timestamps_written();
    s.dispatches = last_dispatches_ = rec.dispatch_count();

    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &s.cmd;
    SLOSH_VK(vkQueueSubmit(ctx_.queue(), 1, &si, s.fence));
    s.in_flight = true;
    order_.push_back(k);
    ++frames_;
    return true;
}

void Pipeline::set_refinement(int halvings) {
    if (halvings == refinement_) return;
    base_time_ = time();
    base_steps_ = steps_;
    refinement_ = halvings;
}

std::optional<Image> Pipeline::take_image(bool wait) {
    while (ready_.empty() && wait && !order_.empty()) retire_oldest();
    if (ready_.empty()) return std::nullopt;
    Image img = std::move(ready_.front());
    ready_.pop_front();
    return img;
}

void Pipeline::prepare() {
    if (blowup_) return;
    const Slot& s = *slots_[std::size_t(frames_ % kFramesInFlight)];
    while (s.in_flight) retire_oldest();
}

void Pipeline::finish() {
    while (!order_.empty()) retire_oldest();
}

Profile Pipeline::profile(int since) const {
    Profile p;
    const auto from = [&](const std::vector<double>& v) {
        return std::vector<double>(v.begin() + std::min<std::ptrdiff_t>(std::max(since, 0), std::ptrdiff_t(v.size())), v.end());
    };
    p.frames = int(from(frame_gpu_ms_).size());
    p.median_gpu_ms = median(from(frame_gpu_ms_));
    p.median_dispatches = median(from(frame_dispatches_));
    for (std::size_t k = 0; k < pass_order_.size(); ++k) {
        std::vector<double> ms, dispatches;
        for (std::size_t e = 0; e < pass_ms_[k].size(); ++e)
            if (pass_frames_[k][e] >= since) {
                ms.push_back(pass_ms_[k][e]);
                dispatches.push_back(pass_dispatches_[k][e]);
            }
        p.passes.push_back({pass_order_[k], median(ms), median(dispatches)});
    }
    return p;
}

double Pipeline::frame_gpu_ms(int frame) const {
    return frame >= 0 && std::size_t(frame) < frame_gpu_ms_.size() ? frame_gpu_ms_[std::size_t(frame)] : -1.0;
}

std::vector<std::string> Pipeline::step_passes() const {
    std::vector<std::string> names;
    for (System* s : systems_)
        for (std::string_view n : s->step_passes()) names.emplace_back(n);
    return names;
}

}  // namespace slosh::frame
