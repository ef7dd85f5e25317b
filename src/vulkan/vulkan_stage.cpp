// SPDX-License-Identifier: BSD-3-Clause
// Stages 1-2 on a Vulkan device: traverse.comp traces a batch of points into a device
// hash table, compact.comp lists the table's keys, the host radix-sorts them. The result
// equals the serial stage's exactly. Rays longer than a step budget are saved and resumed
// by further dispatches. A table that overflows is grown and the scan
// rerun; at the largest table the table is flushed to the host and the batch rerun, so
// no key is ever lost.
#include "vulkan/vulkan_stage.hpp"

#include "core/update_sort.hpp"
#include "vulkan/buffer.hpp"
#include "vulkan/command_stream.hpp"
#include "vulkan/compute_pipeline.hpp"
#include "vulkan/device.hpp"
#include "vulkan/error.hpp"
#include "vulkan/instance.hpp"
#include "vulkan/physical_device.hpp"
#include "vulkan/validation.hpp"

#include <common/layout.h>
#include <cstdint>  // the generated SPIR-V headers use uint32_t without including it
#include <compact_spv.h>
#include <traverse_spv.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace octoray::detail {

namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are uploaded as packed floats");

constexpr std::size_t kMinSlots = std::size_t{1} << 12;
constexpr std::size_t kMaxSlots = std::size_t{1} << 28;  // 2 GiB of slots
constexpr uint32_t kMaxProbes = 256;
// Steps before a ray's walk is saved and resumed by the next dispatch: bounds the work of
// one invocation (lavapipe ends any shader after 65535 loop iterations) and lets long
// rays spread over several dispatches.
constexpr uint32_t kStepBudget = 4096;
constexpr VkDeviceSize kBatchStatsBytes = offsetof(gpu::TraverseCounters, overflow);
enum Timestamp : uint32_t { kBeforeTraverse, kAfterTraverse, kAfterCompact, kTimestampCount };

uint32_t group_count(std::size_t invocations) {
  return static_cast<uint32_t>((invocations + OCTORAY_LOCAL_SIZE_X - 1) / OCTORAY_LOCAL_SIZE_X);
}

class VulkanStage final : public UpdateStage {
 public:
  VulkanStage(const TraversalParams& params, int device_index, const VulkanStageLimits& limits)
      : params_(params), batch_points_(std::max<std::size_t>(1, limits.batch_points)) {
    instance_ = vk::Instance::create(vk::validation_requested());
    const auto devices = vk::enumerate_physical_devices(*instance_);
    device_ = vk::Device::create(vk::choose_physical_device(devices, device_index));
    max_slots_ = std::min(kMaxSlots, std::bit_floor(device_->physical().max_buffer_bytes / sizeof(uint64_t)));
    if (limits.max_table_slots > 0) max_slots_ = std::min(max_slots_, std::bit_floor(limits.max_table_slots));
    max_slots_ = std::max(max_slots_, kMinSlots);
    traverse_ = vk::ComputePipeline::create(*device_, traverse_spv, 4, sizeof(gpu::TraversePush));
    compact_ = vk::ComputePipeline::create(*device_, compact_spv, 3, sizeof(gpu::CompactPush));
    commands_ = vk::CommandStream::create(*device_, kTimestampCount);
    counters_ = vk::Buffer::create(*device_, sizeof(gpu::TraverseCounters), vk::MemoryUse::host_access);
    points_ = vk::Buffer::create(*device_, batch_points_ * sizeof(Eigen::Vector3f), vk::MemoryUse::host_access);
    // Two halves: the states a resume dispatch reads, and those it writes.
    states_ = vk::Buffer::create(*device_, 2 * batch_points_ * sizeof(gpu::RayState), vk::MemoryUse::device_only);
  }

  void compute(const Scan& scan, ScanUpdates& out) override {
    if (!begin_scan(scan, out)) return;
    ensure_table(slots_for(scan));  // may use less of the buffer than the last scan: clears less
    double device_traverse_s = 0.0, device_compact_s = 0.0;
    while (!trace_scan(scan, out)) {
      device_traverse_s += out.device_traverse_s;
      device_compact_s += out.device_compact_s;
      out.clear();
      ensure_table(active_slots_ * 2);
    }
    out.device_traverse_s += device_traverse_s;
    out.device_compact_s += device_compact_s;
    last_unique_ = out.updates.size();
  }

 private:
  /// Slots for about twice the scan's unique keys: bounded by its ray steps, and by the
  /// last scan's count (consecutive scans of one log are alike).
  std::size_t slots_for(const Scan& scan) const {
    double steps = 0.0;
    for (const Eigen::Vector3f& p : scan.points_world) {
      const Eigen::Vector3f d = p - scan.origin_world;
      double l1 = std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z());
      if (!std::isfinite(l1)) continue;
      const double length = d.norm();
      if (params_.max_range_m >= 0.0 && length > params_.max_range_m) l1 *= params_.max_range_m / length;
      steps += l1 * params_.inverse_resolution + 2.0;
    }
    double keys = steps;
    if (last_unique_ > 0) keys = std::min(keys, 1.25 * static_cast<double>(last_unique_));
    const double wanted = std::min(2.0 * keys, static_cast<double>(max_slots_));
    return std::max(kMinSlots, std::bit_ceil(static_cast<std::size_t>(wanted)));
  }

  void ensure_table(std::size_t slots) {
    active_slots_ = std::clamp(slots, kMinSlots, max_slots_);
    if (table_ && table_->size_bytes() >= active_slots_ * sizeof(uint64_t)) return;
    table_.reset();
    compacted_.reset();
    table_ = vk::Buffer::create(*device_, active_slots_ * sizeof(uint64_t), vk::MemoryUse::device_only);
    compacted_ = vk::Buffer::create(*device_, active_slots_ * sizeof(uint64_t), vk::MemoryUse::host_access);
    traverse_->bind({points_.get(), table_.get(), counters_.get(), states_.get()});
    compact_->bind({table_.get(), counters_.get(), compacted_.get()});
  }

  /// False when the table overflowed and can still grow: the caller grows it and reruns.
  bool trace_scan(const Scan& scan, ScanUpdates& out) {
    const auto& points = scan.points_world;
    auto* counters = static_cast<gpu::TraverseCounters*>(counters_->mapped());
    std::size_t begin = 0, batch = batch_points_, flushes = 0;
    bool table_needs_clear = true;
    while (begin < points.size()) {
      const std::size_t count = std::min(batch, points.size() - begin);
      const bool last = begin + count == points.size();
      const bool on_clear_table = table_needs_clear;
      std::memcpy(points_->mapped(), points.data() + begin, count * sizeof(Eigen::Vector3f));

      commands_->begin();
      commands_->barrier();
      if (table_needs_clear) clear_table();
      commands_->fill(*counters_, 0, kBatchStatsBytes, 0);
      commands_->barrier();
      commands_->timestamp(kBeforeTraverse);
      const gpu::TraversePush push = traverse_push(scan, OCTORAY_TRAVERSE_START, count, 0);
      traverse_->record_dispatch(commands_->recording(), &push, group_count(count));
      commands_->barrier();
      commands_->timestamp(kAfterTraverse);
      if (last) record_compaction();  // in the same submission, unless rays are resumed
      commands_->timestamp(kAfterCompact);
      commands_->submit_and_wait("ray traversal");
      table_needs_clear = false;
      out.device_traverse_s += commands_->elapsed_s(kBeforeTraverse, kAfterTraverse);
      out.device_compact_s += commands_->elapsed_s(kAfterTraverse, kAfterCompact);
      const bool resumed = resume_long_rays(scan, out);

      if (counters->overflow != 0) {
        if (active_slots_ < max_slots_) return false;
        if (on_clear_table) {  // this batch alone fills the largest table: split it
          if (batch == 1) throw vk::VulkanError("one ray has more keys than the largest Vulkan hash table holds");
          batch /= 2;
        } else {  // keep what the table holds, then rerun the batch on a cleared table
          compact_now(out);
          append_compacted(out);
          ++flushes;
        }
        table_needs_clear = true;
        continue;
      }
      out.counters += RayCounters{counters->rays, counters->ray_steps, counters->dropped_rays,
                                  counters->non_finite_points};
      begin += count;
      if (last && resumed) compact_now(out);
      if (last) append_compacted(out);
    }
    radix_sort_updates(out.updates, scratch_);
    if (flushes > 0) unique_occupied_wins(out.updates);
    return true;
  }

  /// Dispatches resume passes until no ray is left suspended (or the table overflowed);
  /// true when there was any.
  bool resume_long_rays(const Scan& scan, ScanUpdates& out) {
    const auto* counters = static_cast<const gpu::TraverseCounters*>(counters_->mapped());
    bool resumed = false;
    for (uint32_t half = 0; counters->overflow == 0 && counters->suspended > 0; half ^= 1) {
      const uint32_t pending = counters->suspended;
      commands_->begin();
      commands_->barrier();
      commands_->fill(*counters_, offsetof(gpu::TraverseCounters, suspended), sizeof(uint32_t), 0);
      commands_->barrier();
      commands_->timestamp(kBeforeTraverse);
      const gpu::TraversePush push = traverse_push(scan, OCTORAY_TRAVERSE_RESUME, pending, half);
      traverse_->record_dispatch(commands_->recording(), &push, group_count(pending));
      commands_->barrier();
      commands_->timestamp(kAfterTraverse);
      commands_->submit_and_wait("resumed ray traversal");
      out.device_traverse_s += commands_->elapsed_s(kBeforeTraverse, kAfterTraverse);
      resumed = true;
    }
    return resumed;
  }

  /// `states_half`: which half of the state buffer this dispatch reads (RESUME).
  gpu::TraversePush traverse_push(const Scan& scan, uint32_t mode, std::size_t count, uint32_t states_half) const {
    gpu::TraversePush push{};
    push.resolution_m = params_.resolution_m;
    push.inverse_resolution = params_.inverse_resolution;
    push.max_range_m = params_.max_range_m;
    push.origin_x = scan.origin_world.x();
    push.origin_y = scan.origin_world.y();
    push.origin_z = scan.origin_world.z();
    push.table_mask = static_cast<uint32_t>(active_slots_ - 1);
    push.max_probes = kMaxProbes;
    push.mode = mode;
    push.item_count = static_cast<uint32_t>(count);
    push.step_budget = kStepBudget;
    // Resume dispatch k reads half k % 2; the start dispatch writes half 0.
    push.states_in = static_cast<uint32_t>(states_half * batch_points_);
    push.states_out = static_cast<uint32_t>((mode == OCTORAY_TRAVERSE_RESUME ? 1 - states_half : 0) * batch_points_);
    return push;
  }

  void clear_table() {
    commands_->fill(*table_, 0, active_slots_ * sizeof(uint64_t), 0);
    commands_->fill(*counters_, kBatchStatsBytes, VK_WHOLE_SIZE, 0);
  }

  void record_compaction() {
    commands_->fill(*counters_, offsetof(gpu::TraverseCounters, output_count), sizeof(uint32_t), 0);
    commands_->barrier();
    gpu::CompactPush push{};
    push.table_mask = static_cast<uint32_t>(active_slots_ - 1);
    const uint32_t groups = std::min(group_count(active_slots_), device_->physical().max_group_count_x);
    push.invocation_count = groups * OCTORAY_LOCAL_SIZE_X;
    compact_->record_dispatch(commands_->recording(), &push, groups);
    commands_->barrier();
  }

  void compact_now(ScanUpdates& out) {
    commands_->begin();
    commands_->barrier();
    commands_->timestamp(kAfterTraverse);
    record_compaction();
    commands_->timestamp(kAfterCompact);
    commands_->submit_and_wait("hash table compaction");
    out.device_compact_s += commands_->elapsed_s(kAfterTraverse, kAfterCompact);
  }

  void append_compacted(ScanUpdates& out) const {
    const auto* counters = static_cast<const gpu::TraverseCounters*>(counters_->mapped());
    const auto* entries = static_cast<const VoxelUpdate*>(compacted_->mapped());
    out.updates.insert(out.updates.end(), entries, entries + counters->output_count);
  }

  TraversalParams params_;
  std::size_t batch_points_;
  std::unique_ptr<vk::Instance> instance_;
  std::unique_ptr<vk::Device> device_;
  std::unique_ptr<vk::ComputePipeline> traverse_;
  std::unique_ptr<vk::ComputePipeline> compact_;
  std::unique_ptr<vk::CommandStream> commands_;
  std::unique_ptr<vk::Buffer> counters_;
  std::unique_ptr<vk::Buffer> points_;
  std::unique_ptr<vk::Buffer> states_;
  std::unique_ptr<vk::Buffer> table_;
  std::unique_ptr<vk::Buffer> compacted_;
  std::size_t max_slots_ = kMinSlots;
  std::size_t active_slots_ = kMinSlots;
  std::size_t last_unique_ = 0;
  UpdateList scratch_;
};

}  // namespace

std::unique_ptr<UpdateStage> make_vulkan_stage(const TraversalParams& params, int device_index,
                                               const VulkanStageLimits& limits) {
  return std::make_unique<VulkanStage>(params, device_index, limits);
}

}  // namespace octoray::detail
