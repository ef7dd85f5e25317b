// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/backend.hpp>

#include "core/vulkan_probe.hpp"

namespace octoray {

namespace detail {
#ifndef OCTORAY_HAVE_VULKAN
const VulkanProbe& probe_vulkan() {
  static const VulkanProbe probe{{}, "this build has no Vulkan backend (OCTORAY_WITH_VULKAN=OFF)"};
  return probe;
}
#endif
}  // namespace detail

std::string_view to_string(Backend backend) {
  switch (backend) {
    case Backend::automatic: return "auto";
    case Backend::serial: return "serial";
    case Backend::tbb: return "tbb";
    case Backend::vulkan: return "vulkan";
  }
  return "unknown";
}

std::optional<Backend> parse_backend(std::string_view name) {
  for (Backend b : {Backend::automatic, Backend::serial, Backend::tbb, Backend::vulkan})
    if (name == to_string(b)) return b;
  return std::nullopt;
}

std::string backend_unavailable_reason(Backend backend) {
  if (backend != Backend::vulkan) return {};
  const auto& probe = detail::probe_vulkan();
  if (!probe.error.empty()) return probe.error;
  if (probe.devices.empty()) return "no Vulkan device found";
  std::string reasons;
  for (const ComputeDevice& device : probe.devices) {
    if (device.usable) return {};
    reasons += (reasons.empty() ? "" : "; ") + device.name + " " + device.reason;
  }
  return "no usable Vulkan device: " + reasons;
}

bool backend_available(Backend backend) { return backend_unavailable_reason(backend).empty(); }

Backend resolve_backend(Backend backend) {
  if (backend != Backend::automatic) return backend;
  return backend_available(Backend::vulkan) ? Backend::vulkan : Backend::tbb;
}

std::vector<ComputeDevice> list_compute_devices() { return detail::probe_vulkan().devices; }

}  // namespace octoray
