// SPDX-License-Identifier: BSD-3-Clause
// RayCaster's casts on a Vulkan device: the backend table's ray caster of the vulkan row.
#pragma once

#include "core/grid_caster.hpp"

#include <cstddef>
#include <memory>

namespace octoray::detail {

/// Rays uploaded per dispatch; tests shrink it to force several batches.
struct VulkanCastLimits {
  std::size_t batch_rays = std::size_t{1} << 18;
  uint32_t step_budget = 4096;  ///< voxel steps per invocation before a cast is saved
};

/// Casts on device `device_index` (-1: the best usable). @throws std::runtime_error
/// naming the device and what it lacks when none fits (shaderFloat64 among them).
std::unique_ptr<GridCaster> make_vulkan_ray_caster(int device_index, const VulkanCastLimits& limits);
inline std::unique_ptr<GridCaster> make_vulkan_ray_caster(int device_index) {
  return make_vulkan_ray_caster(device_index, VulkanCastLimits{});
}

}  // namespace octoray::detail
