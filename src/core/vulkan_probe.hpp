// SPDX-License-Identifier: BSD-3-Clause
// What the Vulkan loader reports, probed once per process; a stub in builds without
// OCTORAY_WITH_VULKAN.
#pragma once

#include <octoray/backend.hpp>

#include <string>
#include <vector>

namespace octoray::detail {

struct VulkanProbe {
  std::vector<ComputeDevice> devices;
  std::string error;  ///< why no device list could be had (no loader, no driver, ...)
};

const VulkanProbe& probe_vulkan();

}  // namespace octoray::detail
