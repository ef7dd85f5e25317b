// SPDX-License-Identifier: BSD-3-Clause
// castRay on a ClassGrid with four rays walked side by side in AVX2 lanes.
#pragma once

#include "core/class_grid.hpp"

#include <octoray/ray_cast.hpp>

#include <span>
#include <vector>

namespace octoray::detail {

/// What one batch of casts asks, the same for each of its rays.
struct CastQuery {
  double resolution_m = 0.1;
  float occupied_log_odds = 0.0f;
  bool ignore_unknown = false;
  double max_range_m = -1.0;
};

/// hits[i] for rays [begin, end), each as Octree::cast_ray answers it, with the voxels'
/// classes from `grid`: in AVX2 lanes when the CPU has them, else one ray at a time.
void cast_on_grid(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays, std::size_t begin,
                  std::size_t end, std::vector<RayHit>& hits);

/// cast_on_grid one ray at a time: the reference the lanes are tested against, and the
/// walk of CPUs without AVX2.
void cast_on_grid_one_by_one(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays,
                             std::size_t begin, std::size_t end, std::vector<RayHit>& hits);

}  // namespace octoray::detail
