// SPDX-License-Identifier: BSD-3-Clause
#include "vulkan/buffer.hpp"

#include "vulkan/error.hpp"

namespace octoray::vk {

std::unique_ptr<Buffer> Buffer::create(const Device& device, VkDeviceSize size_bytes, MemoryUse use) {
  std::unique_ptr<Buffer> buffer(new Buffer(device));
  buffer->size_bytes_ = size_bytes;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size_bytes;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(device.handle(), &info, nullptr, &buffer->buffer_), "vkCreateBuffer");

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device.handle(), buffer->buffer_, &requirements);
  const bool host = use == MemoryUse::host_access;
  const VkMemoryPropertyFlags required =
      host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT : 0;
  // Host-read results prefer cached memory; device-only data prefers device-local.
  const VkMemoryPropertyFlags preferred =
      host ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  const auto type = device.find_memory_type(requirements.memoryTypeBits, required, preferred);
  if (!type) throw VulkanError("Vulkan device has no host-visible coherent memory for a buffer");

  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = *type;
  check(vkAllocateMemory(device.handle(), &allocate, nullptr, &buffer->memory_), "vkAllocateMemory");
  check(vkBindBufferMemory(device.handle(), buffer->buffer_, buffer->memory_, 0), "vkBindBufferMemory");
  if (host) check(vkMapMemory(device.handle(), buffer->memory_, 0, VK_WHOLE_SIZE, 0, &buffer->mapped_), "vkMapMemory");
  return buffer;
}

Buffer::~Buffer() {
  if (buffer_ != VK_NULL_HANDLE) vkDestroyBuffer(device_.handle(), buffer_, nullptr);
  if (memory_ != VK_NULL_HANDLE) vkFreeMemory(device_.handle(), memory_, nullptr);  // unmaps too
}

}  // namespace octoray::vk
