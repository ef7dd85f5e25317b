// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan backend's row of the backend table: what the loader reports (probed once
// per process) and the stage.
#pragma once

#include "core/backend_table.hpp"
#include "vulkan/vulkan_stage.hpp"

#include <string>
#include <vector>

namespace octoray::detail {

/// Why no usable Vulkan device exists; empty when one does.
std::string vulkan_unavailable_reason();
/// Auto takes Vulkan only on a GPU: a CPU implementation (lavapipe) is slower than TBB on
/// the same cores, so it runs only when asked for by name.
AutoOffer vulkan_auto_offer();
std::vector<ComputeDevice> list_vulkan_devices();

}  // namespace octoray::detail
