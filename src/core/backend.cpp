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

namespace {
// `auto` wants a GPU: a CPU implementation of Vulkan (lavapipe) is slower than TBB on the
// same cores, so it only runs when asked for by name.
const ComputeDevice* auto_vulkan_device() {
  for (const ComputeDevice& device : detail::probe_vulkan().devices)
    if (device.usable && device.type != "CPU") return &device;
  return nullptr;
}
}  // namespace

Backend resolve_backend(Backend backend) {
  if (backend != Backend::automatic) return backend;
  return auto_vulkan_device() != nullptr ? Backend::vulkan : Backend::tbb;
}

std::string explain_backend(Backend requested) {
  const Backend resolved = resolve_backend(requested);
  std::string line = "backend " + std::string(to_string(resolved));
  if (requested == Backend::automatic) line = "backend auto: " + std::string(to_string(resolved));
  if (resolved == Backend::vulkan) {
    if (const ComputeDevice* device = auto_vulkan_device()) return line + " on " + device->name;
    return line;
  }
  if (requested != Backend::automatic) return line;
  const std::string why = backend_unavailable_reason(Backend::vulkan);
  return line + " (no Vulkan GPU: " + (why.empty() ? "only CPU implementations of Vulkan" : why) + ")";
}

std::vector<ComputeDevice> list_compute_devices() { return detail::probe_vulkan().devices; }

}  // namespace octoray
