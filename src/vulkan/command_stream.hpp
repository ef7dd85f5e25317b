// SPDX-License-Identifier: BSD-3-Clause
// One command buffer recorded, submitted and waited for at a time, with a timestamp
// query pool for GPU time per stage.
#pragma once

#include "vulkan/buffer.hpp"
#include "vulkan/device.hpp"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>

namespace octoray::vk {

class CommandStream {
 public:
  static std::unique_ptr<CommandStream> create(const Device& device, uint32_t timestamp_count);
  ~CommandStream();
  CommandStream(const CommandStream&) = delete;
  CommandStream& operator=(const CommandStream&) = delete;

  /// Starts recording; waits for nothing (the previous submission was waited for).
  VkCommandBuffer begin();
  /// The command buffer being recorded (valid between begin() and submit_and_wait()).
  VkCommandBuffer recording() const { return commands_; }
  void fill(const Buffer& buffer, VkDeviceSize offset_bytes, VkDeviceSize size_bytes, uint32_t value);
  /// The first `size_bytes` of `from` into `to` (host-written data into device-local memory).
  void copy(const Buffer& from, const Buffer& to, VkDeviceSize size_bytes);
  /// Makes all earlier transfer and compute writes visible to later transfers, compute
  /// and host reads.
  void barrier();
  void timestamp(uint32_t slot);
  /// Submits what was recorded and blocks until it finished. @throws VulkanError on
  /// device loss, exhausted memory or a hang.
  void submit_and_wait(const char* what);
  /// GPU seconds between two timestamps of the last submission (0 without timestamps).
  double elapsed_s(uint32_t from_slot, uint32_t to_slot) const;

 private:
  explicit CommandStream(const Device& device) : device_(device) {}
  const Device& device_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  uint32_t timestamp_count_ = 0;
};

}  // namespace octoray::vk
