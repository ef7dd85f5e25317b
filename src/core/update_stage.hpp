// SPDX-License-Identifier: BSD-3-Clause
// Stages 1-2 behind one interface: a scan in, its sorted unique voxel updates out.
// The serial stage is the specification; the TBB and Vulkan stages are its siblings.
#pragma once

#include "core/ray_keys.hpp"

#include <octoray/backend.hpp>
#include <octoray/octree.hpp>
#include <octoray/scan.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace octoray::detail {

struct ScanUpdates {
  std::vector<VoxelUpdate> updates;  ///< sorted, unique keys; bit 0 set for occupied
  uint64_t rays = 0;                 ///< finite points traced
  uint64_t ray_steps = 0;            ///< free keys emitted, duplicates included
  uint64_t dropped_rays = 0;         ///< origin or end outside the key range
  uint64_t non_finite_points = 0;    ///< NaN/Inf points, skipped
  double device_traverse_s = 0.0;    ///< GPU time of the traversal kernels (Vulkan only)
  double device_compact_s = 0.0;     ///< GPU time of the compaction kernel (Vulkan only)

  void clear() {
    updates.clear();  // keeps the capacity for the next scan
    rays = ray_steps = dropped_rays = non_finite_points = 0;
    device_traverse_s = device_compact_s = 0.0;
  }
};

class UpdateStage {
 public:
  virtual ~UpdateStage() = default;
  virtual void compute(const Scan& scan, ScanUpdates& out) = 0;
};

std::unique_ptr<UpdateStage> make_serial_stage(const TraversalParams& params);
std::unique_ptr<UpdateStage> make_tbb_stage(const TraversalParams& params);
/// Sizes of the Vulkan stage's buffers; tests shrink them to force batching and table
/// flushes.
struct VulkanStageLimits {
  std::size_t batch_points = std::size_t{1} << 18;  ///< points uploaded per dispatch
  std::size_t max_table_slots = 0;                  ///< 0: as large as the device allows
};

/// The Vulkan stage on device `device_index` (-1: the best usable one); defined only in
/// builds with OCTORAY_WITH_VULKAN. @throws std::runtime_error naming why no device fits.
std::unique_ptr<UpdateStage> make_vulkan_stage(const TraversalParams& params, int device_index,
                                               const VulkanStageLimits& limits = {});

/// Whether a point can be traced at all (OctoMap's arithmetic is undefined on NaN/Inf).
inline bool is_finite(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace octoray::detail
