// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/config.hpp>
#include <octoray/key.hpp>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace octomap {
class OcTree;
}

namespace octoray {

namespace detail {
struct OctreeStorage;
struct OctreeAccess;
}  // namespace detail

/// @brief Handle to one node of an Octree; valid until the tree is next modified.
struct NodeRef {
  uint32_t arena = 0;
  uint32_t index = 0;
  friend bool operator==(const NodeRef&, const NodeRef&) = default;
};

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

/// @brief A probabilistic occupancy octree of 16 levels, node for node the tree that
/// octomap::OcTree builds. Children are stored as blocks of 8 nodes in arrays, one pool
/// for each of the root's 8 subtrees (so they can be updated in parallel).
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
