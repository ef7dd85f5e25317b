// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace octoray {

/// @brief Where stages 1-2 (ray traversal, per-scan dedup) run. `automatic` picks
/// vulkan when a usable GPU exists, else tbb.
enum class Backend { automatic, serial, tbb, vulkan };

/// @brief "auto" or the backend's name, as `--backend` takes it.
std::string_view to_string(Backend backend);
/// @brief Parses "auto" or a name of all_backends().
std::optional<Backend> parse_backend(std::string_view name);
/// @brief Every backend this build knows (not `automatic`), available here or not, in the
/// order lists show them: serial, tbb, vulkan.
std::vector<Backend> all_backends();
/// @brief What `backend` runs on, in a few words (for help texts).
std::string_view backend_help(Backend backend);
/// @brief Whether this build and machine can run `backend`.
bool backend_available(Backend backend);
/// @brief The backend `automatic` stands for on this machine: vulkan when a usable Vulkan
/// GPU exists (a CPU implementation such as lavapipe only by name), else tbb. Others map
/// to themselves.
Backend resolve_backend(Backend backend);
/// @brief One line for the user: the backend `requested` resolves to, and why for auto.
std::string explain_backend(Backend requested);
/// @brief Why `backend` cannot run here, in one line; empty when it can.
std::string backend_unavailable_reason(Backend backend);

/// @brief A Vulkan device as `octoray devices` lists it.
struct ComputeDevice {
  int index = 0;  ///< the number `--device N` and MapperOptions::device_index take
  std::string name;
  std::string type;  ///< "discrete GPU", "integrated GPU", "virtual GPU", "CPU" or "other"
  std::string api_version;
  bool usable = false;  ///< has every feature the vulkan backend needs
  std::string reason;   ///< what it lacks, when not usable
};

/// @brief The Vulkan devices of this machine (none in a build without Vulkan).
std::vector<ComputeDevice> list_compute_devices();

}  // namespace octoray
