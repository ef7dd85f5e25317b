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

  void clear() {
    updates.clear();  // keeps the capacity for the next scan
    rays = ray_steps = dropped_rays = non_finite_points = 0;
  }
};

class UpdateStage {
 public:
  virtual ~UpdateStage() = default;
  virtual void compute(const Scan& scan, ScanUpdates& out) = 0;
};

std::unique_ptr<UpdateStage> make_serial_stage(const TraversalParams& params);
std::unique_ptr<UpdateStage> make_tbb_stage(const TraversalParams& params);

/// Whether a point can be traced at all (OctoMap's arithmetic is undefined on NaN/Inf).
inline bool is_finite(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace octoray::detail
