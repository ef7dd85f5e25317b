// SPDX-License-Identifier: BSD-3-Clause
// The per-point loop of stages 1-2, shared by the CPU stages: the serial stage runs it
// over a whole scan, the TBB stage over one run of points per task.
#pragma once

#include "core/bbx_trace.hpp"
#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

#include <span>

namespace octoray::detail {

/// OctoMap's computeUpdate for each finite point of `points` from a finite `origin`: the
/// free keys and occupied endpoints go into `collector`, the counts are added to `counters`.
inline void trace_points(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                         const TraversalParams& params, KeyCollector& collector, RayCounters& counters) {
  if (params.bbx) {
    trace_points_in_bbx(origin, points, params, *params.bbx, collector, counters);
    return;
  }
  RayCounters run;
  KeyCollector::Cursor cursor(collector);
  for (const Eigen::Vector3f& point : points) {
    if (!is_finite(point)) {
      ++run.non_finite_points;
      continue;
    }
    ++run.rays;
    const RayResult result = trace_point(
        origin, point, params,
        [&](const Key& key) {
          cursor.add_free(key);
          ++run.ray_steps;
        },
        [&](const Key& key) { cursor.add_occupied(key); });
    if (result == RayResult::dropped) ++run.dropped_rays;
  }
  counters += run;
}

}  // namespace octoray::detail
