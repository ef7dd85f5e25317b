// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan backend's stage: stages 1-2 on a device, equal to the serial stage's output.
#pragma once

#include "core/update_stage.hpp"

#include <cstddef>

namespace octoray::detail {

/// Sizes of the Vulkan stage's buffers; tests shrink them to force batching and table
/// flushes.
struct VulkanStageLimits {
  std::size_t batch_points = std::size_t{1} << 18;  ///< points uploaded per dispatch
  std::size_t max_table_slots = 0;                  ///< 0: as large as the device allows
};

/// The Vulkan stage on device `device_index` (-1: the best usable one).
/// @throws std::runtime_error naming why no device fits.
std::unique_ptr<UpdateStage> make_vulkan_stage(const TraversalParams& params, int device_index,
                                               const VulkanStageLimits& limits = {});

}  // namespace octoray::detail
