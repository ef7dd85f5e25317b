// SPDX-License-Identifier: BSD-3-Clause
// cast_rays.comp on a device: the ClassGrid copied once per load into device-local
// memory (on a discrete GPU every cast step reads it), the rays of each batch written to
// and the answers read from host-visible memory (each is touched once). Casts that run
// out of their step budget are saved and resumed by further dispatches of the batch.
#include "vulkan/vulkan_ray_caster.hpp"

#include "core/ray_keys.hpp"
#include "vulkan/buffer.hpp"
#include "vulkan/command_stream.hpp"
#include "vulkan/compute_pipeline.hpp"
#include "vulkan/device.hpp"
#include "vulkan/error.hpp"
#include "vulkan/instance.hpp"
#include "vulkan/physical_device.hpp"
#include "vulkan/validation.hpp"

#include <common/cast_layout.h>
#include <cstdint>  // the generated SPIR-V headers use uint32_t without including it
#include <cast_rays_spv.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace octoray::detail {

namespace {

static_assert(sizeof(Ray) == 6 * sizeof(float), "rays are uploaded as packed floats");

uint32_t group_count(std::size_t invocations) {
  return static_cast<uint32_t>((invocations + OCTORAY_CAST_LOCAL_SIZE_X - 1) / OCTORAY_CAST_LOCAL_SIZE_X);
}

class VulkanRayCaster final : public GridCaster {
 public:
  VulkanRayCaster(int device_index, const VulkanCastLimits& limits)
      : batch_rays_(std::max<std::size_t>(1, limits.batch_rays)), step_budget_(std::max<uint32_t>(1, limits.step_budget)) {
    instance_ = vk::Instance::create(vk::validation_requested());
    const auto devices = vk::enumerate_physical_devices(*instance_);
    device_ = vk::Device::create(vk::choose_physical_device(devices, device_index));
    pipeline_ = vk::ComputePipeline::create(*device_, cast_rays_spv, 6, sizeof(gpu::CastPush));
    commands_ = vk::CommandStream::create(*device_, 0);
    counters_ = vk::Buffer::create(*device_, sizeof(gpu::CastCounters), vk::MemoryUse::host_access);
  }

  void load(const ClassGrid& grid) override {
    table_.reset();
    mixed_.reset();
    const ClassGrid::Layout layout = grid.layout();
    const std::size_t entries = std::size_t{layout.size[0]} * layout.size[1] * layout.size[2];
    table_ = upload(layout.table, entries * sizeof(uint32_t));
    mixed_ = upload(layout.mixed, grid.mixed_word_count() * sizeof(uint64_t));
    std::copy_n(layout.min, 3, grid_min_);
    std::copy_n(layout.size, 3, grid_size_);
    bound_ = false;  // the pipeline's bindings point at the old grid
  }

  void cast(double resolution_m, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
            std::vector<RayHit>& hits) override {
    if (!table_) throw std::logic_error("VulkanRayCaster::cast before load");
    hits.resize(rays.size());
    for (std::size_t begin = 0; begin < rays.size(); begin += batch_rays_) {
      const std::size_t count = std::min(batch_rays_, rays.size() - begin);
      ensure_batch(count);
      std::memcpy(rays_->mapped(), rays.data() + begin, count * sizeof(Ray));
      gpu::CastPush push = push_for(resolution_m, ignore_unknown, max_range_m);
      push.mode = OCTORAY_CAST_START;
      push.item_count = static_cast<uint32_t>(count);
      dispatch(push, "ray casting");
      // Resume dispatch k reads half k % 2 of the states and writes the other.
      for (uint32_t half = 0; pending() > 0; half ^= 1) {
        push.mode = OCTORAY_CAST_RESUME;
        push.item_count = pending();
        push.states_in = static_cast<uint32_t>(half * rays_capacity_);
        push.states_out = static_cast<uint32_t>((1 - half) * rays_capacity_);
        dispatch(push, "resumed ray casting");
      }
      read_results(resolution_m, count, hits.data() + begin);
    }
  }

 private:
  /// A device-local buffer holding `size_bytes` from `data`, through a staging buffer.
  std::unique_ptr<vk::Buffer> upload(const void* data, std::size_t size_bytes) {
    const VkDeviceSize limit = device_->physical().max_buffer_bytes;
    if (size_bytes > limit)
      throw vk::VulkanError("the map's voxel-class grid needs a buffer of " + std::to_string(size_bytes >> 20) +
                            " MiB, more than " + device_->physical().description.name + " binds (" +
                            std::to_string(limit >> 20) + " MiB)");
    const VkDeviceSize bytes = std::max<VkDeviceSize>(size_bytes, 4);  // an empty grid still binds a buffer
    auto staging = vk::Buffer::create(*device_, bytes, vk::MemoryUse::host_access);
    if (size_bytes > 0) std::memcpy(staging->mapped(), data, size_bytes);
    auto buffer = vk::Buffer::create(*device_, bytes, vk::MemoryUse::device_only);
    commands_->begin();
    commands_->copy(*staging, *buffer, bytes);
    commands_->barrier();
    commands_->submit_and_wait("voxel-class grid upload");
    return buffer;
  }

  /// Buffers for batches of `count` rays, bound with the grid's.
  void ensure_batch(std::size_t count) {
    if (count > rays_capacity_) {
      rays_ = vk::Buffer::create(*device_, count * sizeof(Ray), vk::MemoryUse::host_access);
      results_ = vk::Buffer::create(*device_, count * sizeof(gpu::CastResult), vk::MemoryUse::host_access);
      // Two halves: the states a resume dispatch reads, and those it writes.
      states_ = vk::Buffer::create(*device_, 2 * count * sizeof(gpu::CastState), vk::MemoryUse::device_only);
      rays_capacity_ = count;
      bound_ = false;
    }
    if (bound_) return;
    pipeline_->bind({rays_.get(), table_.get(), mixed_.get(), results_.get(), states_.get(), counters_.get()});
    bound_ = true;
  }

  gpu::CastPush push_for(double resolution_m, bool ignore_unknown, double max_range_m) const {
    gpu::CastPush push{};
    push.resolution_m = resolution_m;
    push.inverse_resolution = 1.0 / resolution_m;  // as CastWalk::begin
    push.max_range_m = max_range_m;
    std::copy_n(grid_min_, 3, push.grid_min);
    std::copy_n(grid_size_, 3, push.grid_size);
    push.ignore_unknown = ignore_unknown ? 1 : 0;
    push.step_budget = step_budget_;
    return push;
  }

  void dispatch(const gpu::CastPush& push, const char* what) {
    commands_->begin();
    commands_->fill(*counters_, 0, sizeof(gpu::CastCounters), 0);
    commands_->barrier();
    pipeline_->record_dispatch(commands_->recording(), &push, group_count(push.item_count));
    commands_->barrier();
    commands_->submit_and_wait(what);
  }

  uint32_t pending() const { return static_cast<const gpu::CastCounters*>(counters_->mapped())->suspended; }

  void read_results(double resolution_m, std::size_t count, RayHit* hits) const {
    const auto* results = static_cast<const gpu::CastResult*>(results_->mapped());
    for (std::size_t i = 0; i < count; ++i) {
      RayHit hit;
      hit.has_end = (results[i].flags & OCTORAY_CAST_HAS_END) != 0;
      if (hit.has_end) {
        hit.hit = (results[i].flags & OCTORAY_CAST_HIT) != 0;
        const uint32_t* key = results[i].key;
        hit.end_key = Key{static_cast<uint16_t>(key[0]), static_cast<uint16_t>(key[1]), static_cast<uint16_t>(key[2])};
        for (int axis = 0; axis < 3; ++axis)
          hit.end_m[axis] = static_cast<float>(key_to_coord(hit.end_key[axis], resolution_m));
      }
      hits[i] = hit;
    }
  }

  std::size_t batch_rays_;
  uint32_t step_budget_;
  std::unique_ptr<vk::Instance> instance_;
  std::unique_ptr<vk::Device> device_;
  std::unique_ptr<vk::ComputePipeline> pipeline_;
  std::unique_ptr<vk::CommandStream> commands_;
  std::unique_ptr<vk::Buffer> counters_;
  std::unique_ptr<vk::Buffer> table_;
  std::unique_ptr<vk::Buffer> mixed_;
  std::unique_ptr<vk::Buffer> rays_;
  std::unique_ptr<vk::Buffer> results_;
  std::unique_ptr<vk::Buffer> states_;
  std::size_t rays_capacity_ = 0;  ///< rays the batch buffers hold
  bool bound_ = false;             ///< the pipeline's bindings are the buffers above
  uint32_t grid_min_[3] = {0, 0, 0};
  uint32_t grid_size_[3] = {0, 0, 0};
};

}  // namespace

std::unique_ptr<GridCaster> make_vulkan_ray_caster(int device_index, const VulkanCastLimits& limits) {
  return std::make_unique<VulkanRayCaster>(device_index, limits);
}

}  // namespace octoray::detail
