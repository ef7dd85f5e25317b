// SPDX-License-Identifier: BSD-3-Clause
#include "vulkan/vulkan_backend.hpp"

#include "vulkan/error.hpp"
#include "vulkan/instance.hpp"
#include "vulkan/physical_device.hpp"

namespace octoray::detail {

namespace {

struct VulkanProbe {
  std::vector<ComputeDevice> devices;
  std::string error;  ///< why no device list could be had (no loader, no driver, ...)
};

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

const ComputeDevice* usable_gpu() {
  for (const ComputeDevice& device : probe_vulkan().devices)
    if (device.usable && device.type != "CPU") return &device;
  return nullptr;
}

}  // namespace

std::string vulkan_unavailable_reason() {
  const VulkanProbe& probe = probe_vulkan();
  if (!probe.error.empty()) return probe.error;
  if (probe.devices.empty()) return "no Vulkan device found";
  std::string reasons;
  for (const ComputeDevice& device : probe.devices) {
    if (device.usable) return {};
    reasons += (reasons.empty() ? "" : "; ") + device.name + " " + device.reason;
  }
  return "no usable Vulkan device: " + reasons;
}

AutoOffer vulkan_auto_offer() {
  if (const ComputeDevice* gpu = usable_gpu()) return {true, "on " + gpu->name};
  const std::string why = vulkan_unavailable_reason();
  return {false, "no Vulkan GPU: " + (why.empty() ? "only CPU implementations of Vulkan" : why)};
}

std::vector<ComputeDevice> list_vulkan_devices() { return probe_vulkan().devices; }

}  // namespace octoray::detail
