// SPDX-License-Identifier: BSD-3-Clause
// Validation-layer switch and message count, free of Vulkan types so tests can use it.
#pragma once

#include <cstdint>

namespace octoray::vk {

/// Environment variable that turns on VK_LAYER_KHRONOS_validation for every instance
/// octoray creates ("1" = on). The tests set it.
inline constexpr const char* kValidationEnv = "OCTORAY_VULKAN_VALIDATION";

bool validation_requested();

/// Validation messages (warnings and errors) reported since the process started.
uint64_t validation_message_count();

}  // namespace octoray::vk
