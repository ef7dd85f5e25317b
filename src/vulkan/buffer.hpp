// SPDX-License-Identifier: BSD-3-Clause
// A storage buffer with its own memory: device-local for data only shaders touch, or
// host-visible and persistently mapped for data the host writes or reads (on lavapipe
// and other unified-memory devices both are the same memory, so nothing is copied).
#pragma once

#include "vulkan/device.hpp"

#include <vulkan/vulkan.h>

#include <memory>

namespace octoray::vk {

enum class MemoryUse { device_only, host_access };

class Buffer {
 public:
  /// @throws VulkanError (out of memory, or no suitable memory type).
  static std::unique_ptr<Buffer> create(const Device& device, VkDeviceSize size_bytes, MemoryUse use);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size_bytes() const { return size_bytes_; }
  /// Host pointer to the contents (host_access buffers only; coherent memory).
  void* mapped() const { return mapped_; }

 private:
  explicit Buffer(const Device& device) : device_(device) {}
  const Device& device_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_bytes_ = 0;
  void* mapped_ = nullptr;
};

}  // namespace octoray::vk
