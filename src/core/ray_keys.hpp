// SPDX-License-Identifier: BSD-3-Clause
// Stage 1, the specification: OctoMap's computeRayKeys and computeUpdate for one point,
// step for step in the same float and double arithmetic (docs/compatibility.md lists
// what is reproduced).
#pragma once

#include "core/bbx_limit.hpp"
#include "core/walk_key.hpp"

#include <octoray/key.hpp>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>

namespace octoray::detail {

struct TraversalParams {
  double resolution_m = 0.1;
  double inverse_resolution = 10.0;  ///< 1.0 / resolution_m, as OctoMap multiplies by it
  double max_range_m = -1.0;         ///< negative: unlimited
  /// OctoMap's bounding-box limit; a stage that cannot apply it refuses it (backend table).
  std::optional<BoundingBoxLimit> bbx;
};

inline TraversalParams make_traversal_params(double resolution_m, double max_range_m) {
  return TraversalParams{resolution_m, 1.0 / resolution_m, max_range_m, std::nullopt};
}

/// Key of a point of float or double coordinates, or nothing when one is outside the key range.
template <typename Scalar>
inline std::optional<Key> point_to_key(const Eigen::Matrix<Scalar, 3, 1>& p, double inverse_resolution) {
  const auto x = coord_to_key(p.x(), inverse_resolution);
  const auto y = coord_to_key(p.y(), inverse_resolution);
  const auto z = coord_to_key(p.z(), inverse_resolution);
  if (!x || !y || !z) return std::nullopt;
  return Key{*x, *y, *z};
}

/// octomath::Vector3::norm(): the squares summed in float, the root taken in double.
inline double octomap_norm(const Eigen::Vector3f& v) {
  const float squared = v.x() * v.x() + v.y() * v.y() + v.z() * v.z();
  return std::sqrt(static_cast<double>(squared));
}

/// computeRayKeys at the top of its loop: the voxel it is in, where it stops, and the
/// Amanatides-Woo state. Walks of several rays can run side by side (ray_lanes.hpp), each
/// doing this arithmetic.
struct RayWalk {
  uint16_t key[3];     ///< the current voxel; the origin's before the first step
  uint16_t target[3];  ///< the end voxel, never emitted
  int step[3];
  double t_max[3];
  double t_delta[3];
  float length;
};

enum class RayStart { dropped, empty, walk };

/// computeRayKeys up to its loop, given the keys of `origin` and `end` (nothing where one is
/// outside the key range): `dropped` when one is (OctoMap then drops the whole ray), `empty`
/// when both share a voxel, else the walk, whose origin voxel is the ray's first free key.
/// The keys are arguments because a scan's rays share the origin's key, and a ray that ends
/// at its point has the point's key: a caller that needs them too computes each once.
[[gnu::always_inline]] inline RayStart start_ray_with_keys(const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                                           const std::optional<Key>& key_origin,
                                                           const std::optional<Key>& key_end,
                                                           const TraversalParams& tp, RayWalk& walk) {
  if (!key_origin || !key_end) return RayStart::dropped;
  if (*key_origin == *key_end) return RayStart::empty;

  Eigen::Vector3f direction = end - origin;
  walk.length = static_cast<float>(octomap_norm(direction));
  direction /= walk.length;

  walk.key[0] = key_origin->x, walk.key[1] = key_origin->y, walk.key[2] = key_origin->z;
  walk.target[0] = key_end->x, walk.target[1] = key_end->y, walk.target[2] = key_end->z;
  for (int i = 0; i < 3; ++i) {
    walk.step[i] = direction[i] > 0.0f ? 1 : (direction[i] < 0.0f ? -1 : 0);
    if (walk.step[i] != 0) {
      double voxel_border = key_to_coord(walk.key[i], tp.resolution_m);
      voxel_border += static_cast<float>(walk.step[i] * tp.resolution_m * 0.5);
      walk.t_max[i] = (voxel_border - origin[i]) / direction[i];
      walk.t_delta[i] = tp.resolution_m / std::fabs(direction[i]);
    } else {
      walk.t_max[i] = std::numeric_limits<double>::max();
      walk.t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  return RayStart::walk;
}

/// start_ray_with_keys with the keys computed here, as computeRayKeys does.
[[gnu::always_inline]] inline RayStart start_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                                 const TraversalParams& tp, RayWalk& walk) {
  return start_ray_with_keys(origin, end, point_to_key(origin, tp.inverse_resolution),
                             point_to_key(end, tp.inverse_resolution), tp, walk);
}

/// computeRayKeys' loop: `emit_free(walk_key)` for each voxel after the origin's (its Key is
/// walk_key.key(); the collector takes the WalkKey itself). Returns how many it emitted.
template <class EmitFree>
[[gnu::always_inline]] inline uint64_t walk_ray(const RayWalk& walk, EmitFree&& emit_free) {
  // The walk in scalars: an array indexed by `dim` would go through memory every step.
  WalkKey key = WalkKey::of(walk.key);
  const WalkKey target = WalkKey::of(walk.target);
  const uint64_t step_x = WalkKey::step_of(0, walk.step[0]), step_y = WalkKey::step_of(1, walk.step[1]),
                 step_z = WalkKey::step_of(2, walk.step[2]);
  double t_x = walk.t_max[0], t_y = walk.t_max[1], t_z = walk.t_max[2];
  const double length = walk.length;  // OctoMap compares its double tMax with the float length
  // OctoMap's step, its nested ifs: the axis of the smallest tMax moves, ties to the higher
  // axis; false, not moving, when that tMax is beyond `limit`.
  const auto step = [&](double limit) {
    if (t_x < t_y) {
      if (t_x < t_z) {
        if (t_x > limit) return false;
        key.fields += step_x;
        t_x += walk.t_delta[0];
        return true;
      }
    } else if (t_y < t_z) {
      if (t_y > limit) return false;
      key.fields += step_y;
      t_y += walk.t_delta[1];
      return true;
    }
    if (t_z > limit) return false;
    key.fields += step_z;
    t_z += walk.t_delta[2];
    return true;
  };
  step(std::numeric_limits<double>::infinity());  // OctoMap's first step, checked only after
  // After a step OctoMap stops at the end key, or, as rounding can carry the walk past it,
  // once min(tMax) is beyond the ray's length; else it adds the key. That min is the tMax
  // of the axis that steps next (no tMax is NaN), so the next step's choice tests it.
  while (key != target) {
    const WalkKey reached = key;
    if (!step(length)) break;
    emit_free(reached);
  }
  // Counted once here rather than at every step: each step moves one axis one voxel in its
  // direction, so the steps are the key's distance from the origin's, the last one not emitted.
  const WalkKey origin = WalkKey::of(walk.key);
  uint64_t steps = 0;
  for (int axis = 0; axis < 3; ++axis)
    steps += static_cast<uint64_t>(walk.step[axis] * (key.field(axis) - origin.field(axis)));
  return steps - 1;
}

/// Calls `emit_free(key)` for each free key of the ray, origin voxel first; false when the
/// origin or the end lies outside the key range (OctoMap then drops the whole ray).
/// Always inlined (as trace_point): the emitters' state then stays in registers.
template <class EmitFree>
[[gnu::always_inline]] inline bool compute_ray_keys(const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                                    const TraversalParams& tp, EmitFree&& emit_free) {
  RayWalk walk;
  const RayStart start = start_ray(origin, end, tp, walk);
  if (start != RayStart::walk) return start == RayStart::empty;
  emit_free(Key{walk.key[0], walk.key[1], walk.key[2]});
  walk_ray(walk, [&](const WalkKey& key) { emit_free(key.key()); });
  return true;
}

/// What one point of a scan contributes, as OccupancyOcTreeBase::computeUpdate.
enum class RayResult { traced, dropped };

/// Where a point's ray ends: at the point, whose voxel is then occupied, or cut at the
/// max range, where nothing is occupied.
struct RayEnd {
  Eigen::Vector3f end;
  bool hit;
};

inline RayEnd ray_end(const Eigen::Vector3f& origin, const Eigen::Vector3f& point, const TraversalParams& tp) {
  const Eigen::Vector3f offset = point - origin;
  if (tp.max_range_m < 0.0 || octomap_norm(offset) <= tp.max_range_m) return {point, true};
  // Vector3::normalized(): divide by the float-cast double norm.
  Eigen::Vector3f direction = offset;
  const double norm = octomap_norm(offset);
  if (norm > 0) direction /= static_cast<float>(norm);
  return {origin + direction * static_cast<float>(tp.max_range_m), false};
}

template <class EmitFree, class EmitOccupied>
[[gnu::always_inline]] inline RayResult trace_point(const Eigen::Vector3f& origin, const Eigen::Vector3f& point,
                                                    const TraversalParams& tp, EmitFree&& emit_free,
                                                    EmitOccupied&& emit_occupied) {
  const RayEnd ray = ray_end(origin, point, tp);
  const bool traced = compute_ray_keys(origin, ray.end, tp, emit_free);
  if (ray.hit)
    if (const auto key = point_to_key(point, tp.inverse_resolution)) emit_occupied(*key);
  return traced ? RayResult::traced : RayResult::dropped;
}

}  // namespace octoray::detail
