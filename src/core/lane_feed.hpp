// SPDX-License-Identifier: BSD-3-Clause
// The AVX2 lanes' per-ray setup (ray_lanes.cpp): trace_points' scalar part of each point up
// to the walk (is_finite, ray_end, the end key, start_ray_with_keys), done for four points
// at a time in AVX2 registers with each ray's float and double operations of the
// specification in its order. The walks come out in a small buffer of arrays, one per walk
// field, from which the lanes whose rays end take the next ones without a store and reload
// of every lane.
#pragma once

#include "core/key_collector.hpp"
#include "core/ray_keys.hpp"
#include "core/update_stage.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace octoray::detail {

/// Walks set up and not yet taken, in the lanes' layout: keys are 16-bit fields x, y, z of a
/// 64-bit word, a step is +1, -1 or 0 as the 16-bit field at its axis's place.
struct ReadyWalks {
  static constexpr int kCapacity = 32;
  /// Eight slots past the last walk (as many as the widest lanes take at once) are always
  /// readable and inactive: a lane that reads them once the points are used up stops.
  static constexpr int kPastLast = 8;
  static constexpr int kSlots = kCapacity + kPastLast;
  alignas(32) double t_max[3][kSlots];
  alignas(32) double t_delta[3][kSlots];
  alignas(32) double length[kSlots];  ///< the float length, as the walk compares it
  alignas(32) uint64_t key[kSlots];   ///< the origin's key
  alignas(32) uint64_t target[kSlots];
  alignas(32) uint64_t step[3][kSlots];
  alignas(32) uint64_t active[kSlots];  ///< all ones for a walk, 0 past the last
};

/// Sets up the rays of `points` from `origin` into `walks`, in point order; counts points,
/// rays, drops and each walk's first step (its origin voxel) as trace_points does, and adds
/// hit rays' occupied keys and the origin's free key (once) to `collector`.
class LaneFeed {
 public:
  LaneFeed(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points, const TraversalParams& params,
           RayCounters& run, KeyCollector& collector);

  /// Moves the walks not yet taken to the front, then sets up rays until the buffer is
  /// full or the points are used up. Leaves walks.active 0 past the last walk.
  void fill();

  std::size_t ready() const { return count_ - taken_; }
  bool used_up() const { return next_ == points_.size(); }
  std::size_t taken() const { return taken_; }
  /// Marks `count` walks from taken() as taken, or all of them when fewer are ready (the
  /// lanes that took none read inactive slots).
  void take(std::size_t count) { taken_ = count < ready() ? taken_ + count : count_; }

  ReadyWalks walks;

 private:
  void set_border_offsets(const Key& origin_key);
  void set_up_four(const Eigen::Vector3f* points, int point_count);
  void keep_untaken();

  const Eigen::Vector3f origin_;
  const std::optional<Key> origin_key_;
  const uint64_t origin_packed_;  ///< the origin's key as the walks hold keys
  std::span<const Eigen::Vector3f> points_;
  const TraversalParams& params_;
  RayCounters& run_;
  KeyCollector& collector_;
  /// The brick of the last occupied key.
  struct OccupiedBrick {
    uint64_t packed = ~uint64_t{0};  ///< packed brick coordinates
    uint64_t* words = nullptr;       ///< its occupied bits
  } occupied_brick_;
  /// Per axis, voxel border minus origin for a positive and a negative step: the
  /// specification's (key_to_coord + (float)(step * res * 0.5)) - origin, the same for all
  /// of a scan's rays.
  double border_offset_[3][2];
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::size_t taken_ = 0;
  bool origin_added_ = false;
};

}  // namespace octoray::detail
