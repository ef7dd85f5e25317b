// SPDX-License-Identifier: BSD-3-Clause
#include "tree_diff.hpp"

#include <cstring>

namespace octoray::cli {

namespace {

class DiffWalk {
 public:
  DiffWalk(const Octree& a, const Octree& b) : a_(a), b_(b) {}

  void visit(std::optional<NodeRef> node_a, std::optional<NodeRef> node_b, const Key& key, int depth) {
    const DiffSide side_a = describe(a_, node_a), side_b = describe(b_, node_b);
    if (!side_a.exists || !side_b.exists) {
      (side_a.exists ? result_.only_in_a : result_.only_in_b) += count_nodes(side_a.exists ? a_ : b_,
                                                                             side_a.exists ? *node_a : *node_b);
      record(key, depth, side_a, side_b);
      return;
    }
    // Bitwise, as operator== compares: -0 and 0 or two NaNs are told apart.
    if (std::memcmp(&side_a.log_odds, &side_b.log_odds, sizeof(float)) != 0 || side_a.child_mask != side_b.child_mask) {
      ++result_.differing_nodes;
      record(key, depth, side_a, side_b);
    }
    if (depth == kTreeDepth) return;
    for (int i = 0; i < 8; ++i) {
      const bool in_a = side_a.child_mask & (1u << i), in_b = side_b.child_mask & (1u << i);
      if (!in_a && !in_b) continue;
      visit(in_a ? std::optional(a_.child(*node_a, i)) : std::nullopt,
            in_b ? std::optional(b_.child(*node_b, i)) : std::nullopt, child_key(key, depth, i), depth + 1);
    }
  }

  TreeDiff result() const { return result_; }

 private:
  static DiffSide describe(const Octree& tree, std::optional<NodeRef> node) {
    if (!node) return {};
    DiffSide side{true, tree.log_odds(*node), 0};
    if (tree.has_children(*node))
      for (int i = 0; i < 8; ++i)
        if (tree.child_exists(*node, i)) side.child_mask |= static_cast<uint8_t>(1u << i);
    return side;
  }

  static std::size_t count_nodes(const Octree& tree, NodeRef node) {
    std::size_t count = 1;
    if (tree.has_children(node))
      for (int i = 0; i < 8; ++i)
        if (tree.child_exists(node, i)) count += count_nodes(tree, tree.child(node, i));
    return count;
  }

  /// Child i of a node at `depth` takes bit (15 - depth) of each key: bit 0 of i is x.
  static Key child_key(Key key, int depth, int i) {
    const int bit = kTreeDepth - 1 - depth;
    key.x |= static_cast<uint16_t>((i & 1) << bit);
    key.y |= static_cast<uint16_t>(((i >> 1) & 1) << bit);
    key.z |= static_cast<uint16_t>(((i >> 2) & 1) << bit);
    return key;
  }

  void record(const Key& key, int depth, const DiffSide& a, const DiffSide& b) {
    if (!result_.first) result_.first = FirstDifference{depth, key, a, b};
  }

  const Octree& a_;
  const Octree& b_;
  TreeDiff result_;
};

}  // namespace

TreeDiff diff_trees(const Octree& a, const Octree& b) {
  DiffWalk walk(a, b);
  if (a.root() || b.root()) walk.visit(a.root(), b.root(), Key{}, 0);
  return walk.result();
}

double node_centre_m(uint16_t key, int depth, double resolution_m) {
  const double keys_per_node = static_cast<double>(1u << (kTreeDepth - depth));
  return (static_cast<double>(key) - kTreeMaxVal + keys_per_node / 2.0) * resolution_m;
}

}  // namespace octoray::cli
