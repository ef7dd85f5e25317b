// SPDX-License-Identifier: BSD-3-Clause
// The one place a failed Vulkan call becomes an exception, worded for the user.
#pragma once

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace octoray::vk {

/// A Vulkan call failed; what() names the call and, for device loss or exhausted
/// memory, says so in plain words.
class VulkanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* result_name(VkResult result);

/// Throws VulkanError unless `result` is VK_SUCCESS; `what` names the operation.
void check(VkResult result, const char* what);

}  // namespace octoray::vk
