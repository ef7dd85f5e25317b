// SPDX-License-Identifier: BSD-3-Clause
// OcTree::castRay as a resumable walk, so that one thread can interleave several rays and
// keep many memory accesses in flight: the cost of a ray cast is the tree lookup of every
// voxel, and at the deep levels each lookup waits on memory.
#pragma once

#include "core/class_grid.hpp"
#include "core/octree_storage.hpp"
#include "core/ray_keys.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

namespace octoray::detail {

/// Answers OcTree::search(key) for a walk of neighbouring keys, one tree level per
/// descend() call. The nodes above the depth where the new key's bits first differ from
/// the previous key's are that key's, so a lookup starts there, not at the root. Each call
/// prefetches what the next one reads.
class PathSearch {
 public:
  enum class Found { pending, leaf, unknown };

  explicit PathSearch(const OctreeStorage& impl) : impl_(impl), empty_(!impl.has_root) {}

  /// Starts looking up `key`.
  void begin(const Key& key) {
    if (empty_) return;
    if (reached_ < 0) {
      path_[0] = NodeRef{kRootArena, 0};
      depth_ = 0;
    } else {
      const auto differing = static_cast<uint16_t>((key.x ^ key_.x) | (key.y ^ key_.y) | (key.z ^ key_.z));
      depth_ = std::min(std::countl_zero(differing), reached_);  // leading equal bits = shared depth
    }
    key_ = key;
    load(path_[depth_]);
  }

  /// One level down: `leaf` when a node without children covers the key (log_odds()),
  /// `unknown` when the key's child is missing, else `pending`.
  Found descend() {
    if (empty_) return Found::unknown;
    if (children_ == kNoChildren) {
      reached_ = depth_;
      return Found::leaf;
    }
    const uint32_t arena = OctreeStorage::child_arena(path_[depth_]);
    const int pos = child_index_at(key_, depth_);
    if (!((impl_.arenas[arena].masks[children_] >> pos) & 1)) {
      reached_ = depth_;
      return Found::unknown;
    }
    path_[++depth_] = NodeRef{arena, children_ * 8 + static_cast<uint32_t>(pos)};
    load(path_[depth_]);
    return Found::pending;
  }

  float log_odds() const { return log_odds_; }

 private:
  /// Reads the node the lookup is at and prefetches its children's mask and the child
  /// the key goes to.
  void load(NodeRef ref) {
    const Node& node = impl_.node(ref);
    children_ = node.children;
    log_odds_ = node.log_odds;
    if (children_ == kNoChildren) return;
    const Arena& arena = impl_.arenas[OctreeStorage::child_arena(ref)];
    __builtin_prefetch(&arena.masks[children_]);
    __builtin_prefetch(arena.block_nodes(children_) + child_index_at(key_, depth_));
  }

  const OctreeStorage& impl_;
  bool empty_;  ///< a tree without root: every key is unknown
  std::array<NodeRef, kTreeDepth + 1> path_;
  int depth_ = 0;     ///< depth of the node the lookup is at
  int reached_ = -1;  ///< depth where the last lookup ended (path_ valid down to it); -1: none
  Key key_;
  uint32_t children_ = kNoChildren;  ///< of the node at depth_
  float log_odds_ = 0.0f;            ///< of the node at depth_
};

/// castRay's walk after its origin: its DDA (which adds the half-voxel offset in double,
/// where computeRayKeys rounds it to float), the key-range edge, the max range and the
/// answer for each voxel looked up.
class CastWalk {
 public:
  /// The castRay of one ray up to its first step; false when that already answers
  /// (result()). `search` looks up the origin (it may keep a previous walk's path).
  bool start(double resolution_m, float occupied_log_odds, const Eigen::Vector3f& origin_m,
             const Eigen::Vector3f& direction, bool ignore_unknown, double max_range_m, PathSearch& search) {
    const auto origin_key = begin(resolution_m, occupied_log_odds, origin_m, ignore_unknown);
    if (!origin_key) return false;
    search.begin(*origin_key);
    PathSearch::Found found;
    while ((found = search.descend()) == PathSearch::Found::pending) {
    }
    return visit(found, search.log_odds()) && aim(direction, max_range_m);
  }

  /// Steps to the next voxel and begins its lookup; false when the walk ends there first.
  bool step(PathSearch& search) {
    if (!advance()) return false;
    search.begin(key());
    return true;
  }

  /// The current voxel's lookup ended: false when that answers the cast.
  bool visit(PathSearch::Found found, float log_odds) {
    if (found == PathSearch::Found::unknown) return visit(VoxelClass::unknown);
    return visit(log_odds >= occupied_ ? VoxelClass::occupied : VoxelClass::free);
  }

  /// The ray's origin voxel, whose class visit() takes next; nothing when the origin is
  /// outside the key range (castRay sets no end).
  std::optional<Key> begin(double resolution_m, float occupied_log_odds, const Eigen::Vector3f& origin_m,
                           bool ignore_unknown) {
    result_ = RayHit{};
    resolution_m_ = resolution_m;
    occupied_ = occupied_log_odds;
    ignore_unknown_ = ignore_unknown;
    origin_ = origin_m;
    const auto origin_key = point_to_key(origin_m, 1.0 / resolution_m);
    if (!origin_key) return std::nullopt;
    current_[0] = origin_key->x;
    current_[1] = origin_key->y;
    current_[2] = origin_key->z;
    return origin_key;
  }

  /// The current voxel's class: false when that answers the cast.
  bool visit(VoxelClass voxel) {
    if (voxel == VoxelClass::occupied) return finish(true);
    return voxel == VoxelClass::free || ignore_unknown_ ? true : finish(false);
  }

  /// castRay's DDA set up from the origin voxel; false for a zero direction (castRay
  /// sets no end).
  bool aim(const Eigen::Vector3f& direction_in, double max_range_m) {
    Eigen::Vector3f direction = direction_in;  // Vector3::normalized()
    const double length = octomap_norm(direction_in);
    if (length > 0)
      for (int axis = 0; axis < 3; ++axis) direction[axis] /= static_cast<float>(length);
    for (int i = 0; i < 3; ++i) {
      step_[i] = direction[i] > 0.0f ? 1 : (direction[i] < 0.0f ? -1 : 0);
      if (step_[i] != 0) {
        const double voxel_border = key_to_coord(current_[i], resolution_m_) + double(step_[i] * resolution_m_ * 0.5);
        t_max_[i] = (voxel_border - origin_[i]) / direction[i];
        t_delta_[i] = resolution_m_ / std::fabs(direction[i]);
      } else {
        t_max_[i] = std::numeric_limits<double>::max();
        t_delta_[i] = std::numeric_limits<double>::max();
      }
      last_key_[i] = step_[i] > 0 ? 2 * kTreeMaxVal - 1 : (step_[i] < 0 ? 0 : -1);
    }
    if (step_[0] == 0 && step_[1] == 0 && step_[2] == 0) return false;  // castRay sets no end
    max_range_sq_ = max_range_m * max_range_m;
    surely_in_range_t_ = std::numeric_limits<double>::max();
    if (max_range_m > 0.0) {
      // A voxel entered at t has its centre within t * |direction| + half its diagonal of
      // the origin, and castRay's float distance errs by far less than the margin (about
      // 1e-7 of the coordinates), so up to this t its range check always passes.
      const double coordinates_m = origin_.cwiseAbs().maxCoeff() + max_range_m;
      const double margin_m = 0.05 * resolution_m_ + 1e-5 * coordinates_m;
      surely_in_range_t_ = (max_range_m - 0.8661 * resolution_m_ - margin_m) / (1.0 + 1e-5);
    }
    return true;
  }

  /// Steps to the next voxel (key(), one apart along last_axis()); false when the walk
  /// ends there first.
  bool advance() {
    int dim;
    if (t_max_[0] < t_max_[1]) {
      dim = t_max_[0] < t_max_[2] ? 0 : 2;
    } else {
      dim = t_max_[1] < t_max_[2] ? 1 : 2;
    }
    if (current_[dim] == last_key_[dim]) return finish(false);  // the edge of the key range
    current_[dim] = static_cast<uint16_t>(current_[dim] + step_[dim]);
    last_axis_ = dim;
    const double entered_t = t_max_[dim];
    t_max_[dim] += t_delta_[dim];
    if (entered_t > surely_in_range_t_ && beyond_range(current_, origin_, resolution_m_, max_range_sq_))
      return finish(false);
    return true;
  }

  int last_axis() const { return last_axis_; }
  Key key() const { return Key{current_[0], current_[1], current_[2]}; }

  const RayHit& result() const { return result_; }

  /// The DDA as aim() set it up, for a walk that goes on elsewhere (cast_lanes.cpp).
  struct Dda {
    const int* step;
    const double* t_max;
    const double* t_delta;
    const int* last_key;  ///< the key range's edge in step's direction (-1: none)
    double surely_in_range_t;
    double max_range_sq;
  };
  Dda dda() const { return Dda{step_, t_max_, t_delta_, last_key_, surely_in_range_t_, max_range_sq_}; }

  /// castRay's max-range test of the voxel at `key`: float differences and squares of its
  /// float centre and the origin, summed in double.
  static bool beyond_range(const uint16_t key[3], const Eigen::Vector3f& origin_m, double resolution_m,
                           double max_range_sq) {
    double distance_sq = 0.0;
    for (int j = 0; j < 3; ++j) {
      const float d = static_cast<float>(key_to_coord(key[j], resolution_m)) - origin_m[j];
      distance_sq += d * d;
    }
    return distance_sq > max_range_sq;
  }

  /// castRay's answer when its walk ends at `key`.
  static RayHit end_at(const Key& key, bool hit, double resolution_m) {
    RayHit result;
    result.hit = hit;
    result.has_end = true;
    result.end_key = key;
    for (int axis = 0; axis < 3; ++axis) result.end_m[axis] = static_cast<float>(key_to_coord(key[axis], resolution_m));
    return result;
  }

 private:
  bool finish(bool hit) {
    result_ = end_at(Key{current_[0], current_[1], current_[2]}, hit, resolution_m_);
    return false;
  }

  RayHit result_;
  double resolution_m_ = 0.1;
  float occupied_ = 0.0f;
  bool ignore_unknown_ = false;
  double max_range_sq_ = 0.0;
  double surely_in_range_t_ = 0.0;  ///< entry t up to which a voxel is within max range
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  uint16_t current_[3] = {0, 0, 0};
  int step_[3] = {0, 0, 0};
  double t_max_[3] = {0, 0, 0};
  double t_delta_[3] = {0, 0, 0};
  int last_key_[3] = {0, 0, 0};  ///< the key range's edge in step_'s direction (-1: none)
  int last_axis_ = 0;
};

}  // namespace octoray::detail
