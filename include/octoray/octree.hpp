// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/config.hpp>
#include <octoray/key.hpp>
#include <octoray/leaf_range.hpp>
#include <octoray/node_ref.hpp>
#include <octoray/ray_cast.hpp>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace octomap {
class OcTree;
}

namespace octoray {

namespace detail {
struct OctreeStorage;
struct OctreeAccess;
}  // namespace detail

/// @brief A node found by Octree::search: its handle, log-odds and depth (0 = root).
struct NodeHit {
  NodeRef ref;
  float log_odds = 0.0f;
  int depth = 0;
};

/// @brief A leaf (a node without children) of the tree: the finest-level key at its
/// centre (as OctoMap's leaf iterator reports it), its depth and its log-odds.
struct Leaf {
  Key key;
  int depth = kTreeDepth;
  float log_odds = 0.0f;
};

/// @brief Axis-aligned metric bounds of the tree's leaves, in metres.
struct Bounds {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

/// @brief One node in pre-order, as stored in an .ot file: log-odds and child mask.
struct PreorderNode {
  float log_odds = 0.0f;
  uint8_t child_mask = 0;
};

/// @brief A key whose leaf changed since the last reset_change_detection(), with
/// OctoMap's changedKeys() value: true = the leaf was created, false = its occupancy
/// flipped (a second flip removes the key again).
struct KeyChange {
  Key key;
  bool created = false;
  friend bool operator==(const KeyChange&, const KeyChange&) = default;
};

/// @brief A probabilistic occupancy octree of 16 levels, node for node the tree that
/// octomap::OcTree builds. Children are stored as blocks of 8 nodes in arrays, one pool
/// for each of the root's 8 subtrees (so they can be updated in parallel).
///
/// Threads: every const member function only reads the tree and keeps no cache, so any
/// number of threads may call const members (search, cast_ray, cast_rays, leaves,
/// compute_ray_keys, occupancy, ...) on one tree at the same time, as long as no thread
/// modifies it meanwhile (a non-const member, a Mapper inserting into it, assignment).
/// A writer needs the tree to itself; leaf iterators and NodeRefs end with the write.
class Octree {
 public:
  Octree(double resolution_m, const LogOddsParams& params);
  Octree(const Octree&);
  Octree& operator=(const Octree&);
  Octree(Octree&&) noexcept;
  Octree& operator=(Octree&&) noexcept;
  ~Octree();

  double resolution_m() const { return resolution_m_; }
  const LogOddsParams& params() const { return params_; }
  bool empty() const;
  bool is_occupied(float log_odds) const { return log_odds >= params_.occupied; }

  /// @brief Number of nodes, as octomap's size().
  std::size_t node_count() const;
  std::size_t leaf_count() const;
  /// @brief Bytes held by the node pools (capacity, not only what is in use).
  std::size_t memory_bytes() const;

  /// @brief Deepest existing node on `key`'s path down to `max_depth`, as OcTree::search.
  std::optional<NodeHit> search(const Key& key, int max_depth = kTreeDepth) const;
  /// @brief Node at a metric point (nothing outside the key range or unknown space).
  std::optional<NodeHit> search(const Eigen::Vector3d& point_m, int max_depth = kTreeDepth) const;

  /// @brief OcTree::coordToKeyChecked: nothing outside [0, 65535] (or for NaN).
  std::optional<Key> coord_to_key(const Eigen::Vector3d& point_m) const;
  /// @brief coordToKeyChecked(point, depth): the key of the depth-`depth` node's centre.
  std::optional<Key> coord_to_key(const Eigen::Vector3d& point_m, int depth) const;
  /// @brief OcTree::keyToCoord(key): the finest voxel's centre, in double per axis.
  Eigen::Vector3d key_to_coord(const Key& key) const;
  /// @brief keyToCoord(key, depth) per axis: centre of the depth-`depth` node holding key.
  Eigen::Vector3d key_to_coord(const Key& key, int depth) const;
  /// @brief OcTree::adjustKeyAtDepth: the centre key of the depth-`depth` node of `key`.
  static Key adjust_key_at_depth(const Key& key, int depth);
  /// @brief OcTree::getNodeSize: edge of a node at `depth` (0 = root), in metres.
  double node_size_m(int depth) const;

  /// @brief Occupancy probability of the node at a point (OcTreeNode::getOccupancy);
  /// nothing in unknown space or outside the key range.
  std::optional<double> occupancy(const Eigen::Vector3d& point_m) const;

  /// @brief OcTree::updateNode(key, log_odds_delta, lazy): early exit at the clamp bound,
  /// add and clamp, expand a pruned leaf, then (unless `lazy`) prune or take the max on
  /// the way up. Returns the node that now holds the key's value.
  NodeHit update_node(const Key& key, float log_odds_delta, bool lazy = false);
  /// @brief updateNode(key, occupied, lazy): adds params().hit or params().miss.
  NodeHit update_node(const Key& key, bool occupied, bool lazy = false);
  /// @brief updateNode(point, ...); nothing (and no change) outside the key range.
  std::optional<NodeHit> update_node(const Eigen::Vector3d& point_m, float log_odds_delta, bool lazy = false);
  std::optional<NodeHit> update_node(const Eigen::Vector3d& point_m, bool occupied, bool lazy = false);
  /// @brief OcTree::insertRay(origin, end, max_range, lazy): a miss for each key of
  /// compute_ray_keys and a hit at `end`; a ray longer than max_range_m (> 0) is cut
  /// there and gets no hit. False (nothing changed) when the ray leaves the key range.
  bool insert_ray(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& end_m, double max_range_m = -1.0,
                  bool lazy = false);
  /// @brief OcTree::computeRayKeys: the voxels from `origin_m` up to, not including, the
  /// voxel of `end_m`, origin first; false (and no keys) when either is out of range.
  bool compute_ray_keys(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& end_m, std::vector<Key>& keys) const;

  /// @brief OcTree::castRay: walks from the origin's voxel along `direction` to the first
  /// occupied voxel (hit = true, end = its centre). Stops with hit = false at an unknown
  /// voxel (unless `ignore_unknown`), beyond `max_range_m` (when > 0, with end the first
  /// voxel beyond), at the edge of the key range, or at once for a zero direction.
  RayHit cast_ray(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& direction, bool ignore_unknown = false,
                  double max_range_m = -1.0) const;
  /// @brief cast_ray for each ray, in parallel on a task arena of `threads` threads (0: all
  /// cores); hits in input order. RayCaster keeps the arena for repeated batches.
  std::vector<RayHit> cast_rays(std::span<const Ray> rays, bool ignore_unknown = false, double max_range_m = -1.0,
                                int threads = 0) const;

  /// @brief Leaves in pre-order (child 0 first), nodes at `max_depth` counting as leaves,
  /// as OcTree::begin_leafs(max_depth); max_depth 0 means 16, as in OctoMap.
  LeafRange leaves(int max_depth = kTreeDepth) const;
  /// @brief As OcTree::begin_leafs_bbx(min_key, max_key, max_depth): the leaves whose
  /// node overlaps the box by OctoMap's test (which also takes a node whose upper face
  /// touches box.min), in the same order. A tree that is one leaf yields it regardless.
  LeafRange leaves_in(const KeyBox& box, int max_depth = kTreeDepth) const;
  /// @brief begin_leafs_bbx(min, max, max_depth): the box's corners through
  /// coord_to_key; empty when either is outside the key range.
  LeafRange leaves_in(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m, int max_depth = kTreeDepth) const;

  /// @brief OcTree::enableChangeDetection. While on, update_node, insert_ray and every
  /// scan a Mapper merges record their leaves' changes.
  void enable_change_detection(bool enabled);
  bool change_detection_enabled() const;
  /// @brief OcTree::resetChangeDetection: forgets the changes recorded so far.
  void reset_change_detection();
  /// @brief OcTree::changedKeys, sorted by key in pre-order (OctoMap's map is unordered).
  std::vector<KeyChange> changed_keys() const;
  std::size_t changed_key_count() const;

  std::optional<NodeRef> root() const;
  bool has_children(NodeRef node) const;
  bool child_exists(NodeRef node, int child_index) const;
  NodeRef child(NodeRef node, int child_index) const;
  float log_odds(NodeRef node) const;
  /// @brief Sets one node's value as it is (no clamping, no update of its parents).
  void set_log_odds(NodeRef node, float log_odds);

  /// @brief Calls `visit` for every leaf in pre-order (child 0 first).
  void for_each_leaf(const std::function<void(const Leaf&)>& visit) const;
  /// @brief Calls `visit` for every node in pre-order, as the .ot format lists them.
  void for_each_node_preorder(const std::function<void(const PreorderNode&)>& visit) const;
  /// @brief Builds a tree from nodes in pre-order; `next` throws on bad input.
  static Octree from_preorder(double resolution_m, const LogOddsParams& params,
                              const std::function<PreorderNode()>& next);

  /// @brief Bounds of all leaves (voxel faces, not centres); nothing for an empty tree.
  std::optional<Bounds> metric_bounds() const;

  /// @brief OctoMap's prune(): collapses equal leaf siblings level by level, bottom up,
  /// stopping at the first level where nothing collapses.
  void prune();
  /// @brief Expands every pruned leaf down to the finest level, as OcTree::expand.
  void expand();
  /// @brief Sets every node to clamp_max or clamp_min by its occupancy.
  void to_max_likelihood();
  /// @brief Sets every inner node to the max of its children, as updateInnerOccupancy.
  void update_inner_occupancy();

  /// @brief Node-for-node copy of an octomap::OcTree (values, structure, parameters).
  static Octree from_octomap(const octomap::OcTree& tree);
  std::unique_ptr<octomap::OcTree> to_octomap() const;

  /// @brief Same structure and bitwise-equal log-odds.
  friend bool operator==(const Octree& a, const Octree& b);

 private:
  friend struct detail::OctreeAccess;  // the library's own stages reach the storage
  double resolution_m_;
  LogOddsParams params_;
  std::unique_ptr<detail::OctreeStorage> impl_;
};

}  // namespace octoray
