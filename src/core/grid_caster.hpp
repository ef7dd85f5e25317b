// SPDX-License-Identifier: BSD-3-Clause
// Ray casting on a ClassGrid somewhere other than this process's TBB threads (a Vulkan
// device): what a backend-table row makes for RayCaster. The CPU walk on the same grid
// (ray_cast.cpp) is the specification it must equal.
#pragma once

#include "core/class_grid.hpp"

#include <octoray/ray_cast.hpp>

#include <span>
#include <vector>

namespace octoray::detail {

class GridCaster {
 public:
  virtual ~GridCaster() = default;
  /// Copies `grid` to where the casts run; later casts use it until the next load.
  virtual void load(const ClassGrid& grid) = 0;
  /// hits[i] = castRay of rays[i] on the loaded grid (a tree of `resolution_m`).
  virtual void cast(double resolution_m, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                    std::vector<RayHit>& hits) = 0;
};

}  // namespace octoray::detail
