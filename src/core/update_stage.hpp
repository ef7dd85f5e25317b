// SPDX-License-Identifier: BSD-3-Clause
// Stages 1-2 behind one interface: a scan in, its sorted unique voxel updates out.
// The serial stage is the specification; the TBB and Vulkan stages are its siblings.
// Each backend's folder makes its stage; src/backend_table.cpp lists them.
#pragma once

#include "core/octree_update.hpp"
#include "core/ray_keys.hpp"

#include <octoray/scan.hpp>
#include <octoray/stats.hpp>

#include <cmath>
#include <memory>
#include <vector>

namespace octoray::detail {

struct ScanUpdates {
  UpdateList updates;  ///< sorted, unique keys; bit 0 set for occupied
  RayCounters counters;
  double device_traverse_s = 0.0;  ///< GPU time of the traversal kernels (Vulkan only)
  double device_compact_s = 0.0;   ///< GPU time of the compaction kernel (Vulkan only)

  void clear() {
    updates.clear();  // keeps the capacity for the next scan
    counters = {};
    device_traverse_s = device_compact_s = 0.0;
  }
};

class UpdateStage {
 public:
  virtual ~UpdateStage() = default;
  virtual void compute(const Scan& scan, ScanUpdates& out) = 0;
};

/// What every stage is made from.
struct StageOptions {
  TraversalParams traversal;
  int threads = 0;        ///< worker threads of a parallel stage; 0: all cores
  int device_index = -1;  ///< Vulkan device; -1: the best usable one
};

/// Whether a point can be traced at all (OctoMap's arithmetic is undefined on NaN/Inf).
inline bool is_finite(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

/// Every stage's first step: clears `out`; false when the scan's origin is not finite,
/// its points then all counted as non-finite and nothing traced.
inline bool begin_scan(const Scan& scan, ScanUpdates& out) {
  out.clear();
  if (is_finite(scan.origin_world)) return true;
  out.counters.non_finite_points = scan.points_world.size();
  return false;
}

}  // namespace octoray::detail
