// SPDX-License-Identifier: BSD-3-Clause
// Leaf iteration over a bounding box and down to a maximum depth, as OctoMap's
// leaf_bbx_iterator: the same leaves, in the same order (pre-order, child 0 first).
#pragma once

#include <octoray/key.hpp>
#include <octoray/node_ref.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

namespace octoray {

class Octree;

/// @brief A box of finest-level keys, both corners included.
struct KeyBox {
  Key min{0, 0, 0};
  Key max{65535, 65535, 65535};
};

/// @brief One leaf as an iteration reports it (OctoMap's iterator getters).
struct LeafView {
  /// getKey(): the finest-level key at the node's centre (its lower corner plus half its
  /// size in keys; the key itself at depth 16).
  Key key;
  int depth = kTreeDepth;            ///< getDepth(); 0 is the root
  Eigen::Vector3d center_m;          ///< getX/getY/getZ(): keyToCoord(key, depth) per axis
  double size_m = 0.0;               ///< getSize(): resolution * 2^(16 - depth)
  float log_odds = 0.0f;             ///< getLogOdds()
  NodeRef ref;                       ///< the node itself (Octree::log_odds, set_log_odds)
};

/// @brief Forward iterator over the leaves of a LeafRange. A node at the range's maximum
/// depth counts as a leaf (it reports its own, inner, value). Invalidated by any change
/// of the tree.
class LeafIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = LeafView;
  using difference_type = std::ptrdiff_t;
  using reference = const LeafView&;
  using pointer = const LeafView*;

  LeafIterator() = default;  ///< the end of every range
  reference operator*() const { return current_; }
  pointer operator->() const { return &current_; }
  LeafIterator& operator++();
  LeafIterator operator++(int) {
    LeafIterator before = *this;
    ++*this;
    return before;
  }
  friend bool operator==(const LeafIterator& a, const LeafIterator& b) {
    if (a.stack_.size() != b.stack_.size()) return false;
    return a.stack_.empty() || (a.tree_ == b.tree_ && a.stack_.back().ref == b.stack_.back().ref);
  }

 private:
  friend class Octree;
  struct Pending {
    NodeRef ref;
    Key key;  ///< centre key, as LeafView::key
    int depth = 0;
  };
  LeafIterator(const Octree& tree, const KeyBox& box, int max_depth);
  /// Expands pending inner nodes until a leaf is on top (or nothing is left).
  void settle();

  const Octree* tree_ = nullptr;
  KeyBox box_;
  int max_depth_ = kTreeDepth;
  std::vector<Pending> stack_;  ///< next leaf on top; children pushed 7 to 0
  LeafView current_;
};

/// @brief The leaves of an Octree in a key box down to a depth; use in a range-for.
class LeafRange {
 public:
  LeafIterator begin() const { return begin_; }
  LeafIterator end() const { return LeafIterator(); }

 private:
  friend class Octree;
  explicit LeafRange(LeafIterator begin) : begin_(std::move(begin)) {}
  LeafIterator begin_;
};

}  // namespace octoray
