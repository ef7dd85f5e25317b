// SPDX-License-Identifier: BSD-3-Clause
#include "core/vulkan_probe.hpp"

#include "vulkan/error.hpp"
#include "vulkan/instance.hpp"
#include "vulkan/physical_device.hpp"

namespace octoray::detail {

const VulkanProbe& probe_vulkan() {
  static const VulkanProbe probe = [] {
    VulkanProbe result;
    try {
      const auto instance = vk::Instance::create(false);
      for (const auto& device : vk::enumerate_physical_devices(*instance)) result.devices.push_back(device.description);
    } catch (const vk::VulkanError& error) {
      result.error = error.what();
    }
    return result;
  }();
  return probe;
}

}  // namespace octoray::detail
