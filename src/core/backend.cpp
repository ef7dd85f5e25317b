// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/backend.hpp>

namespace octoray {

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

bool backend_available(Backend backend) {
  switch (backend) {
    case Backend::automatic:
    case Backend::serial:
    case Backend::tbb: return true;
    case Backend::vulkan: return false;  // the Vulkan backend is not built yet
  }
  return false;
}

Backend resolve_backend(Backend backend) {
  if (backend != Backend::automatic) return backend;
  return backend_available(Backend::vulkan) ? Backend::vulkan : Backend::tbb;
}

}  // namespace octoray
