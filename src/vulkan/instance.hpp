// SPDX-License-Identifier: BSD-3-Clause
// A VkInstance, optionally with the Khronos validation layer and a debug messenger that
// prints and counts its messages.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>

namespace octoray::vk {

class Instance {
 public:
  /// @throws VulkanError when no loader/driver exists or validation is asked for and
  /// the layer is not installed.
  static std::unique_ptr<Instance> create(bool validation);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return instance_; }

 private:
  Instance() = default;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

}  // namespace octoray::vk
