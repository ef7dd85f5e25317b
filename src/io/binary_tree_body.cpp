// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's prune() runs once per depth, deepest first, and stops at the first depth where
// nothing collapses; a node at depth d collapses when its 8 children exist, are leaves by
// then and hold equal (max-likelihood) values. The first walk counts the collapses each
// depth would have without the stop, which fixes where prune() stops; the second writes
// the bytes, dropping the subtree of every node that collapses below that depth.
#include "io/binary_tree_body.hpp"

#include "core/octree_storage.hpp"

#include <array>

namespace octoray::detail {

namespace {

/// A node as the max-likelihood, pruned tree has it.
struct Shape {
  bool leaf = false;
  float value = 0.0f;  ///< max-likelihood log-odds; meaningful for a leaf
};

class BodyWriter {
 public:
  explicit BodyWriter(const Octree& tree) : tree_(tree), storage_(OctreeAccess::storage(tree)) {}

  BinaryTreeBody write() {
    BinaryTreeBody body;
    if (!storage_.has_root) return body;
    count_collapses(kRoot, 0);
    // prune() goes from depth kTreeDepth - 1 up and stops at the first depth without a collapse.
    stop_depth_ = 0;
    for (int depth = kTreeDepth - 1; depth > 0; --depth)
      if (collapses_[depth] == 0) {
        stop_depth_ = depth;
        break;
      }
    std::size_t collapsed = 0;
    for (int depth = stop_depth_ + 1; depth < kTreeDepth; ++depth) collapsed += collapses_[depth];
    body.node_count = tree_.node_count() - 8 * collapsed;
    bytes_ = &body.bytes;
    emit(kRoot, 0);
    return body;
  }

 private:
  static constexpr NodeRef kRoot{kRootArena, 0};

  float max_likelihood(float log_odds) const {
    return tree_.is_occupied(log_odds) ? tree_.params().clamp_max : tree_.params().clamp_min;
  }

  /// Whether 8 child shapes collapse into one leaf (OctoMap's isNodeCollapsible).
  static bool collapsible(uint8_t mask, const std::array<Shape, 8>& children) {
    if (mask != 0xFF) return false;
    for (const Shape& child : children)
      if (!child.leaf || child.value != children[0].value) return false;
    return true;
  }

  Shape count_collapses(NodeRef ref, int depth) {
    if (!storage_.has_children(ref)) return {true, max_likelihood(storage_.node(ref).log_odds)};
    const uint8_t mask = storage_.child_mask(ref);
    std::array<Shape, 8> children{};
    for (int i = 0; i < 8; ++i)
      if ((mask >> i) & 1) children[i] = count_collapses(storage_.child(ref, i), depth + 1);
    if (depth == 0 || !collapsible(mask, children)) return {};
    ++collapses_[depth];
    return {true, children[0].value};
  }

  Shape emit(NodeRef ref, int depth) {
    if (!storage_.has_children(ref)) return {true, max_likelihood(storage_.node(ref).log_odds)};
    const std::size_t at = bytes_->size();
    bytes_->resize(at + 2);
    const uint8_t mask = storage_.child_mask(ref);
    std::array<Shape, 8> children{};
    uint8_t bits[2] = {0, 0};
    // 2 bits a child, children 0-3 then 4-7: free leaf 01, occupied leaf 10, inner 11.
    for (int i = 0; i < 8; ++i) {
      if (!((mask >> i) & 1)) continue;
      children[i] = emit(storage_.child(ref, i), depth + 1);
      const unsigned code = !children[i].leaf ? 3u : (tree_.is_occupied(children[i].value) ? 2u : 1u);
      bits[i / 4] |= static_cast<uint8_t>(code << (2 * (i % 4)));
    }
    if (depth > stop_depth_ && collapsible(mask, children)) {
      bytes_->resize(at);  // a leaf now: its bytes and its children's go
      return {true, children[0].value};
    }
    (*bytes_)[at] = static_cast<char>(bits[0]);
    (*bytes_)[at + 1] = static_cast<char>(bits[1]);
    return {};
  }

  const Octree& tree_;
  const OctreeStorage& storage_;
  std::array<std::size_t, kTreeDepth + 1> collapses_{};
  int stop_depth_ = 0;
  std::vector<char>* bytes_ = nullptr;
};

}  // namespace

BinaryTreeBody binary_tree_body(const Octree& tree) { return BodyWriter(tree).write(); }

}  // namespace octoray::detail
