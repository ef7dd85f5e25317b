// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace octoray {

/// @brief Where stages 1-2 (ray traversal, per-scan dedup) run. `automatic` picks
/// vulkan when a usable device exists, else tbb.
enum class Backend { automatic, serial, tbb, vulkan };

std::string_view to_string(Backend backend);
/// @brief Parses "auto", "serial", "tbb" or "vulkan".
std::optional<Backend> parse_backend(std::string_view name);
/// @brief Whether this build and machine can run `backend`.
bool backend_available(Backend backend);
/// @brief The backend `automatic` stands for on this machine; others map to themselves.
Backend resolve_backend(Backend backend);

}  // namespace octoray
