// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

namespace octoray {

/// @brief What the ray traversal (stage 1) counted.
struct RayCounters {
  uint64_t rays = 0;               ///< rays traversed (finite points)
  uint64_t ray_steps = 0;          ///< free keys emitted by the traversal, duplicates included
  uint64_t dropped_rays = 0;       ///< rays whose origin or end lies outside the key range
  uint64_t non_finite_points = 0;  ///< NaN/Inf points, skipped

  RayCounters& operator+=(const RayCounters& other) {
    rays += other.rays;
    ray_steps += other.ray_steps;
    dropped_rays += other.dropped_rays;
    non_finite_points += other.non_finite_points;
    return *this;
  }
  friend bool operator==(const RayCounters&, const RayCounters&) = default;
};

/// @brief Counters and stage times accumulated over every inserted scan.
struct InsertStats : RayCounters {
  uint64_t scans = 0;
  uint64_t points = 0;             ///< points handed to insert()
  uint64_t voxel_updates = 0;      ///< unique (voxel, scan) updates applied to the tree
  double traverse_s = 0.0;         ///< stage 1 + 2: traversal and dedup
  double merge_s = 0.0;            ///< stage 3: octree update and prune
  double device_traverse_s = 0.0;  ///< vulkan: GPU time of traversal (timestamp queries)
  double device_compact_s = 0.0;   ///< vulkan: GPU time of hash-table compaction
};

}  // namespace octoray
