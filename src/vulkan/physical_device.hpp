// SPDX-License-Identifier: BSD-3-Clause
// Enumerates the Vulkan devices and decides which can run octoray's shaders: those need
// Vulkan 1.2, shaderFloat64 (OctoMap's double steps), shaderInt64 with 64-bit buffer
// atomics (the hash table) and subgroup ballots in compute shaders (compaction).
#pragma once

#include "vulkan/instance.hpp"

#include <octoray/backend.hpp>

#include <vulkan/vulkan.h>

#include <vector>

namespace octoray::vk {

struct PhysicalDevice {
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  ComputeDevice description;  ///< index, name, usable, and why not
  uint32_t queue_family = 0;  ///< a compute queue family
  uint32_t timestamp_valid_bits = 0;
  double timestamp_period_ns = 1.0;
  VkDeviceSize max_buffer_bytes = 0;  ///< largest storage buffer one binding can address
  uint32_t max_group_count_x = 0;
};

std::vector<PhysicalDevice> enumerate_physical_devices(const Instance& instance);

/// The device `index` (as `--device N`), or for -1 the first usable one preferring
/// discrete, then integrated GPUs. @throws VulkanError saying why none fits.
const PhysicalDevice& choose_physical_device(const std::vector<PhysicalDevice>& devices, int index);

}  // namespace octoray::vk
