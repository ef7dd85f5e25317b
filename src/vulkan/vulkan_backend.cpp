// SPDX-License-Identifier: BSD-3-Clause
#include "vulkan/vulkan_backend.hpp"

#include "vulkan/error.hpp"
#include "vulkan/instance.hpp"
#include "vulkan/physical_device.hpp"

#include <filesystem>
#include <string_view>

namespace octoray::detail {

namespace {

bool has_entry_starting_with(const char* folder, std::string_view prefix) {
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error))
    if (it->path().filename().string().starts_with(prefix)) return true;
  return false;
}

/// Whether the system shows a GPU's device node, which every Vulkan GPU driver on Linux
/// opens (Mesa's /dev/dri/renderD*, NVIDIA's /dev/nvidia*, WSL's /dev/dxg). Without one,
/// auto need not load the drivers to learn that only CPU implementations are left: the
/// loader loads them all, lavapipe with LLVM, 0.05 s of CPU and 47 MiB in every run.
bool gpu_device_node_present() {
#if defined(__linux__)
  // Looked up once, as the driver probe is: explaining auto's choice asks again.
  static const bool present = [] {
    std::error_code error;
    return std::filesystem::exists("/dev/dxg", error) || has_entry_starting_with("/dev/dri", "renderD") ||
           has_entry_starting_with("/dev", "nvidia");
  }();
  return present;
#else
  return true;  // no such rule known: ask the drivers
#endif
}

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
  if (!gpu_device_node_present()) return {false, "no Vulkan GPU: no GPU device node in /dev"};
  if (const ComputeDevice* gpu = usable_gpu()) return {true, "on " + gpu->name};
  const std::string why = vulkan_unavailable_reason();
  return {false, "no Vulkan GPU: " + (why.empty() ? "only CPU implementations of Vulkan" : why)};
}

std::vector<ComputeDevice> list_vulkan_devices() { return probe_vulkan().devices; }

}  // namespace octoray::detail
