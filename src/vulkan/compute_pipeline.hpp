// SPDX-License-Identifier: BSD-3-Clause
// A compute pipeline from embedded SPIR-V whose bindings 0..n-1 are storage buffers,
// with push constants and its own descriptor set.
#pragma once

#include "vulkan/buffer.hpp"
#include "vulkan/device.hpp"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>

namespace octoray::vk {

class ComputePipeline {
 public:
  /// @throws VulkanError when the driver rejects the shader or runs out of memory.
  static std::unique_ptr<ComputePipeline> create(const Device& device, std::span<const uint32_t> spirv,
                                                 uint32_t binding_count, uint32_t push_constant_bytes);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  /// Points binding i at buffers[i]; only while no submitted work uses the set.
  void bind(std::initializer_list<const Buffer*> buffers);
  /// Records bind + push constants + dispatch of `group_count_x` work groups.
  void record_dispatch(VkCommandBuffer commands, const void* push_constants, uint32_t group_count_x) const;

 private:
  explicit ComputePipeline(const Device& device) : device_(device) {}
  const Device& device_;
  uint32_t binding_count_ = 0;
  uint32_t push_constant_bytes_ = 0;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace octoray::vk
