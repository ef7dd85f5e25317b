// SPDX-License-Identifier: BSD-3-Clause
// A logical device with one compute queue and the features octoray's shaders use.
#pragma once

#include "vulkan/physical_device.hpp"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <optional>

namespace octoray::vk {

class Device {
 public:
  /// @throws VulkanError when the device cannot be created (e.g. out of memory).
  static std::unique_ptr<Device> create(const PhysicalDevice& physical);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  VkDevice handle() const { return device_; }
  VkQueue queue() const { return queue_; }
  const PhysicalDevice& physical() const { return physical_; }

  /// A memory type allowed by `type_bits` with all `required` flags, preferring one that
  /// also has `preferred`; nothing when none has `required`.
  std::optional<uint32_t> find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                           VkMemoryPropertyFlags preferred) const;

 private:
  explicit Device(const PhysicalDevice& physical) : physical_(physical) {}
  PhysicalDevice physical_;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
};

}  // namespace octoray::vk
