// SPDX-License-Identifier: BSD-3-Clause
// The per-point loop of stages 1-2 under OctoMap's bounding-box limit (computeUpdate's
// bbx branch): only end points inside the box and within max range count; each gives its
// occupied key and the free keys of its ray walked back from the end while inside the box.
// The ray is collected first because OctoMap stops at the first key outside, walking back.
#pragma once

#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

#include <span>
#include <vector>

namespace octoray::detail {

inline void trace_points_in_bbx(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                                const TraversalParams& params, const BoundingBoxLimit& bbx,
                                KeyCollector& collector, RayCounters& counters) {
  RayCounters run;
  std::vector<Key> ray;
  for (const Eigen::Vector3f& point : points) {
    if (!is_finite(point)) {
      ++run.non_finite_points;
      continue;
    }
    if (!bbx.contains(point)) continue;
    if (params.max_range_m >= 0.0 && !(octomap_norm(point - origin) <= params.max_range_m)) continue;
    ++run.rays;
    if (const auto key = point_to_key(point, params.inverse_resolution)) collector.add_occupied(*key);
    ray.clear();
    if (!compute_ray_keys(origin, point, params, [&](const Key& key) { ray.push_back(key); })) {
      ++run.dropped_rays;
      continue;
    }
    for (auto key = ray.rbegin(); key != ray.rend() && bbx.contains(*key); ++key) {
      collector.add_free(*key);
      ++run.ray_steps;
    }
  }
  counters += run;
}

}  // namespace octoray::detail
