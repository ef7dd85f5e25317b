// SPDX-License-Identifier: BSD-3-Clause
#include "vulkan/command_stream.hpp"

#include "vulkan/error.hpp"

#include <string>
#include <vector>

namespace octoray::vk {

namespace {
// Far beyond any scan's work; reaching it means the device hangs.
constexpr uint64_t kFenceTimeoutNs = 600ull * 1000 * 1000 * 1000;
}  // namespace

std::unique_ptr<CommandStream> CommandStream::create(const Device& device, uint32_t timestamp_count) {
  std::unique_ptr<CommandStream> s(new CommandStream(device));
  const VkDevice d = device.handle();
  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = device.physical().queue_family;
  check(vkCreateCommandPool(d, &pool_info, nullptr, &s->pool_), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = s->pool_;
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(d, &allocate, &s->commands_), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  check(vkCreateFence(d, &fence_info, nullptr, &s->fence_), "vkCreateFence");
  if (device.physical().timestamp_valid_bits > 0 && timestamp_count > 0) {
    VkQueryPoolCreateInfo query_info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    query_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    query_info.queryCount = timestamp_count;
    check(vkCreateQueryPool(d, &query_info, nullptr, &s->queries_), "vkCreateQueryPool");
    s->timestamp_count_ = timestamp_count;
  }
  return s;
}

CommandStream::~CommandStream() {
  const VkDevice d = device_.handle();
  if (queries_ != VK_NULL_HANDLE) vkDestroyQueryPool(d, queries_, nullptr);
  if (fence_ != VK_NULL_HANDLE) vkDestroyFence(d, fence_, nullptr);
  if (pool_ != VK_NULL_HANDLE) vkDestroyCommandPool(d, pool_, nullptr);
}

VkCommandBuffer CommandStream::begin() {
  check(vkResetCommandBuffer(commands_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(commands_, &info), "vkBeginCommandBuffer");
  if (queries_ != VK_NULL_HANDLE) vkCmdResetQueryPool(commands_, queries_, 0, timestamp_count_);
  return commands_;
}

void CommandStream::fill(const Buffer& buffer, VkDeviceSize offset_bytes, VkDeviceSize size_bytes, uint32_t value) {
  vkCmdFillBuffer(commands_, buffer.handle(), offset_bytes, size_bytes, value);
}

void CommandStream::copy(const Buffer& from, const Buffer& to, VkDeviceSize size_bytes) {
  const VkBufferCopy region{0, 0, size_bytes};
  vkCmdCopyBuffer(commands_, from.handle(), to.handle(), 1, &region);
}

void CommandStream::barrier() {
  VkMemoryBarrier memory{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  memory.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  memory.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                         VK_ACCESS_HOST_READ_BIT;
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  vkCmdPipelineBarrier(commands_, stages, stages | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &memory, 0, nullptr, 0, nullptr);
}

void CommandStream::timestamp(uint32_t slot) {
  if (queries_ != VK_NULL_HANDLE && slot < timestamp_count_)
    vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries_, slot);
}

void CommandStream::submit_and_wait(const char* what) {
  check(vkEndCommandBuffer(commands_), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &commands_;
  check(vkResetFences(device_.handle(), 1, &fence_), "vkResetFences");
  check(vkQueueSubmit(device_.queue(), 1, &submit, fence_), what);
  const VkResult waited = vkWaitForFences(device_.handle(), 1, &fence_, VK_TRUE, kFenceTimeoutNs);
  if (waited == VK_TIMEOUT) throw VulkanError(std::string("Vulkan device hangs: ") + what + " did not finish in 600 s");
  check(waited, what);
}

double CommandStream::elapsed_s(uint32_t from_slot, uint32_t to_slot) const {
  if (queries_ == VK_NULL_HANDLE) return 0.0;
  uint64_t ticks[2] = {0, 0};
  for (int i = 0; i < 2; ++i)
    check(vkGetQueryPoolResults(device_.handle(), queries_, i == 0 ? from_slot : to_slot, 1, sizeof(uint64_t),
                                &ticks[i], sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
          "vkGetQueryPoolResults");
  const uint32_t bits = device_.physical().timestamp_valid_bits;
  const uint64_t mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
  const uint64_t delta = (ticks[1] - ticks[0]) & mask;
  return static_cast<double>(delta) * device_.physical().timestamp_period_ns * 1e-9;
}

}  // namespace octoray::vk
