// SPDX-License-Identifier: BSD-3-Clause
// Vulkan tests run every instance under the Khronos validation layer and fail on any
// message it reports. Without OCTORAY_HAVE_VULKAN (a build without Vulkan) it does nothing.
#pragma once

#include <gtest/gtest.h>

#ifdef OCTORAY_HAVE_VULKAN
#include "vulkan/validation.hpp"

#include <cstdint>
#include <cstdlib>
#endif

namespace octoray::test {

class VulkanValidation {
 public:
  /// Turns validation on for the instances created from now on, unless the caller set
  /// the switch itself (scripts/gpu-check.sh sets it to 0).
  void start() {
#ifdef OCTORAY_HAVE_VULKAN
    setenv(vk::kValidationEnv, "1", 0);
    messages_before_ = vk::validation_message_count();
    started_ = true;
#endif
  }

  /// Fails the current test when validation reported anything since start().
  void expect_no_messages() const {
#ifdef OCTORAY_HAVE_VULKAN
    if (started_) EXPECT_EQ(vk::validation_message_count(), messages_before_) << "Vulkan validation messages";
#endif
  }

 private:
#ifdef OCTORAY_HAVE_VULKAN
  uint64_t messages_before_ = 0;
  bool started_ = false;
#endif
};

}  // namespace octoray::test
