// SPDX-License-Identifier: BSD-3-Clause
#include "vulkan/physical_device.hpp"

#include "vulkan/error.hpp"

#include <algorithm>
#include <string>

namespace octoray::vk {

namespace {

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

int preference(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

std::string version_string(uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." + std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

/// Fills everything but the handle and index; `reason` lists every missing requirement.
void describe(VkPhysicalDevice handle, PhysicalDevice& device) {
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(handle, &properties);
  ComputeDevice& d = device.description;
  d.name = properties.deviceName;
  d.type = type_name(properties.deviceType);
  d.api_version = version_string(properties.apiVersion);
  device.timestamp_period_ns = properties.limits.timestampPeriod;
  device.max_buffer_bytes = properties.limits.maxStorageBufferRange;
  device.max_group_count_x = properties.limits.maxComputeWorkGroupCount[0];

  std::vector<std::string> missing;
  if (properties.apiVersion < VK_API_VERSION_1_2) {
    missing.push_back("Vulkan 1.2");
  } else {
    VkPhysicalDeviceVulkan11Properties props11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    props11.pNext = &maintenance3;
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &props11;
    vkGetPhysicalDeviceProperties2(handle, &props2);
    device.max_buffer_bytes = std::min<VkDeviceSize>(device.max_buffer_bytes, maintenance3.maxMemoryAllocationSize);
    if (!(props11.subgroupSupportedStages & VK_SHADER_STAGE_COMPUTE_BIT) ||
        !(props11.subgroupSupportedOperations & VK_SUBGROUP_FEATURE_BALLOT_BIT))
      missing.push_back("subgroup ballot in compute shaders");

    VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &features12;
    vkGetPhysicalDeviceFeatures2(handle, &features);
    if (!features.features.shaderFloat64) missing.push_back("shaderFloat64 (OctoMap's double arithmetic)");
    if (!features.features.shaderInt64) missing.push_back("shaderInt64");
    if (!features12.shaderBufferInt64Atomics) missing.push_back("shaderBufferInt64Atomics");
  }

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(handle, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(handle, &family_count, families.data());
  bool has_compute = false;
  for (uint32_t i = 0; i < family_count && !has_compute; ++i) {
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
      has_compute = true;
      device.queue_family = i;
      device.timestamp_valid_bits = families[i].timestampValidBits;
    }
  }
  if (!has_compute) missing.push_back("a compute queue");

  d.usable = missing.empty();
  for (std::size_t i = 0; i < missing.size(); ++i) d.reason += (i == 0 ? "lacks " : ", ") + missing[i];
}

}  // namespace

std::vector<PhysicalDevice> enumerate_physical_devices(const Instance& instance) {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance.handle(), &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> handles(count);
  check(vkEnumeratePhysicalDevices(instance.handle(), &count, handles.data()), "vkEnumeratePhysicalDevices");
  std::vector<PhysicalDevice> devices(count);
  for (uint32_t i = 0; i < count; ++i) {
    devices[i].handle = handles[i];
    devices[i].description.index = static_cast<int>(i);
    describe(handles[i], devices[i]);
  }
  return devices;
}

const PhysicalDevice& choose_physical_device(const std::vector<PhysicalDevice>& devices, int index) {
  if (index >= 0) {
    if (static_cast<std::size_t>(index) >= devices.size())
      throw VulkanError("no Vulkan device " + std::to_string(index) + " (found " + std::to_string(devices.size()) +
                        "; see `octoray devices`)");
    const PhysicalDevice& device = devices[static_cast<std::size_t>(index)];
    if (!device.description.usable)
      throw VulkanError("Vulkan device " + std::to_string(index) + " (" + device.description.name +
                        ") cannot run octoray: it " + device.description.reason);
    return device;
  }
  const PhysicalDevice* best = nullptr;
  int best_rank = 1 << 30;
  std::string reasons;
  for (const PhysicalDevice& device : devices) {
    if (!device.description.usable) {
      reasons += "; " + device.description.name + " " + device.description.reason;
      continue;
    }
    VkPhysicalDeviceProperties properties;
    vkGetPhysicalDeviceProperties(device.handle, &properties);
    if (preference(properties.deviceType) < best_rank) {
      best_rank = preference(properties.deviceType);
      best = &device;
    }
  }
  if (best == nullptr)
    throw VulkanError(devices.empty() ? std::string("no Vulkan device found")
                                      : "no usable Vulkan device" + reasons);
  return *best;
}

}  // namespace octoray::vk
