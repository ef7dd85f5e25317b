// SPDX-License-Identifier: BSD-3-Clause
// The per-point loop of stages 1-2, shared by the CPU stages: the serial stage runs it
// over a whole scan, the TBB stage over one run of points per task.
#pragma once

#include "core/bbx_trace.hpp"
#include "core/key_collector.hpp"
#include "core/update_stage.hpp"

#include <cstdlib>
#include <span>

namespace octoray::detail {

/// walk_ray into `collector` through a `Cursor`, out of the loop over points: alone, the walk
/// has the registers to itself, where inlined there that loop's values push the walk's onto
/// the stack. Returns how many free keys it added.
template <class Cursor>
[[gnu::noinline]] uint64_t walk_free_keys_with(const RayWalk& walk, KeyCollector& collector) {
  Cursor cursor(collector);
  return walk_ray(walk, [&](const WalkKey& key) { cursor.add_free(key); });
}

/// Rays shorter than this, counting the voxels between their origin and end keys along all
/// three axes, cross about six brick borders or fewer. Measured, serial stage: with a brick
/// look-up at every step a long ray's walk took 6-14 % less time (KITTI and Ouster at 0.1 and
/// 0.2 m), the indoor log's rays (18 steps on average) 6-8 % more; one walk for both, even
/// with this choice inside it, was slower than each alone.
constexpr int kShortRayVoxels = 48;

/// walk_free_keys_with the cursor that suits the ray's length.
inline uint64_t walk_free_keys(const RayWalk& walk, KeyCollector& collector) {
  int voxels = 0;
  for (int axis = 0; axis < 3; ++axis) voxels += std::abs(int{walk.target[axis]} - int{walk.key[axis]});
  return voxels < kShortRayVoxels ? walk_free_keys_with<KeyCollector::BrickChangeCursor>(walk, collector)
                                  : walk_free_keys_with<KeyCollector::EveryStepCursor>(walk, collector);
}

/// OctoMap's computeUpdate for each finite point of `points` from a finite `origin`: the
/// free keys and occupied endpoints go into `collector`, the counts are added to `counters`.
/// It is trace_point for each point, with two keys computed once instead of twice (the keys
/// are sets, so the order and the repeats of their insertions do not matter):
/// - the origin's key, the same for every ray of the scan, and its free key, the first
///   free key of every ray that walks;
/// - a hit ray's end key, which is its point's key: computeUpdate's occupied key.
inline void trace_points(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                         const TraversalParams& params, KeyCollector& collector, RayCounters& counters) {
  if (params.bbx) {
    trace_points_in_bbx(origin, points, params, *params.bbx, collector, counters);
    return;
  }
  RayCounters run;
  KeyCollector::Cursor cursor(collector);
  const std::optional<Key> origin_key = point_to_key(origin, params.inverse_resolution);
  bool origin_added = false;
  // Each walk is set up before the previous one walks: the setup's square roots and
  // divisions then take their latency beside that walk, not before this one.
  RayWalk walks[2];
  int set_up = 0;             // where the next ray is set up
  bool walk_waiting = false;  // walks[set_up ^ 1] is set up and not yet walked
  for (const Eigen::Vector3f& point : points) {
    if (!is_finite(point)) {
      ++run.non_finite_points;
      continue;
    }
    ++run.rays;
    const RayEnd ray = ray_end(origin, point, params);
    const std::optional<Key> end_key = point_to_key(ray.end, params.inverse_resolution);
    const RayStart start = start_ray_with_keys(origin, ray.end, origin_key, end_key, params, walks[set_up]);
    if (start == RayStart::dropped) ++run.dropped_rays;
    if (ray.hit && end_key) cursor.add_occupied(*end_key);
    if (start != RayStart::walk) continue;
    if (!origin_added) cursor.add_free(*origin_key);
    origin_added = true;
    if (walk_waiting) run.ray_steps += 1 + walk_free_keys(walks[set_up ^ 1], collector);
    walk_waiting = true;
    set_up ^= 1;
  }
  if (walk_waiting) run.ray_steps += 1 + walk_free_keys(walks[set_up ^ 1], collector);
  counters += run;
}

}  // namespace octoray::detail
