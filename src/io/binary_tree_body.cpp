// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's prune() runs once per depth, deepest first, and stops at the first depth where
// nothing collapses; a node at depth d collapses when its 8 children exist, are leaves by
// then and hold equal (max-likelihood) values. The first walk counts the collapses each
// depth would have without the stop, which fixes where prune() stops; the second writes
// the bytes, dropping the subtree of every node that collapses below that depth. Both
// walks run on the caller's TBB threads, one task per subtree below the top levels.
#include "io/binary_tree_body.hpp"

#include "core/octree_storage.hpp"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <array>
#include <vector>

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
    collect_subtrees(kRoot, 0);
    count_all_collapses();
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
    emit_all(body.bytes);
    return body;
  }

 private:
  static constexpr NodeRef kRoot{kRootArena, 0};
  /// Subtrees below this depth are walked in parallel (up to 8^3 of them), the levels
  /// above once they are done: a pre-order stream is the subtrees' streams in order.
  static constexpr int kSplitDepth = 3;

  /// A subtree at kSplitDepth: its shape, and its bytes once emitted.
  struct Subtree {
    NodeRef ref;
    Shape shape;
    std::vector<char> bytes;
  };
  using Collapses = std::array<std::size_t, kTreeDepth + 1>;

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

  void collect_subtrees(NodeRef ref, int depth) {
    if (depth == kSplitDepth) {
      subtrees_.push_back({ref, {}, {}});
      return;
    }
    if (!storage_.has_children(ref)) return;
    const uint8_t mask = storage_.child_mask(ref);
    for (int i = 0; i < 8; ++i)
      if ((mask >> i) & 1) collect_subtrees(storage_.child(ref, i), depth + 1);
  }

  /// The nodes above kSplitDepth visited in pre-order, each subtree at kSplitDepth taken
  /// from subtrees_ in the order collect_subtrees() listed them.
  template <class AtSubtree, class AtInner>
  Shape walk_top(NodeRef ref, int depth, std::size_t& next_subtree, AtSubtree&& at_subtree, AtInner&& at_inner) {
    if (depth == kSplitDepth) return at_subtree(subtrees_[next_subtree++]);
    if (!storage_.has_children(ref)) return {true, max_likelihood(storage_.node(ref).log_odds)};
    const uint8_t mask = storage_.child_mask(ref);
    std::array<Shape, 8> children{};
    const auto below = [&](int i) {
      return children[i] = walk_top(storage_.child(ref, i), depth + 1, next_subtree, at_subtree, at_inner);
    };
    return at_inner(depth, mask, children, below);
  }

  void count_all_collapses() {
    tbb::combinable<Collapses> below_split([] { return Collapses{}; });
    tbb::parallel_for(std::size_t{0}, subtrees_.size(), [&](std::size_t s) {
      subtrees_[s].shape = count_collapses(subtrees_[s].ref, kSplitDepth, below_split.local());
    });
    collapses_ = below_split.combine([](Collapses a, const Collapses& b) {
      for (int depth = 0; depth <= kTreeDepth; ++depth) a[depth] += b[depth];
      return a;
    });
    std::size_t next_subtree = 0;
    walk_top(
        kRoot, 0, next_subtree, [](const Subtree& subtree) { return subtree.shape; },
        [&](int depth, uint8_t mask, std::array<Shape, 8>& children, auto&& below) -> Shape {
          for (int i = 0; i < 8; ++i)
            if ((mask >> i) & 1) below(i);
          if (depth == 0 || !collapsible(mask, children)) return {};
          ++collapses_[depth];
          return {true, children[0].value};
        });
  }

  Shape count_collapses(NodeRef ref, int depth, Collapses& collapses) const {
    if (!storage_.has_children(ref)) return {true, max_likelihood(storage_.node(ref).log_odds)};
    const uint8_t mask = storage_.child_mask(ref);
    std::array<Shape, 8> children{};
    for (int i = 0; i < 8; ++i)
      if ((mask >> i) & 1) children[i] = count_collapses(storage_.child(ref, i), depth + 1, collapses);
    if (depth == 0 || !collapsible(mask, children)) return {};
    ++collapses[depth];
    return {true, children[0].value};
  }

  void emit_all(std::vector<char>& bytes) {
    tbb::parallel_for(std::size_t{0}, subtrees_.size(), [&](std::size_t s) {
      subtrees_[s].shape = emit(subtrees_[s].ref, kSplitDepth, subtrees_[s].bytes);
    });
    std::size_t total = 0;
    for (const Subtree& subtree : subtrees_) total += subtree.bytes.size();
    bytes.reserve(total + 2 * 584);  // 584 = 1 + 8 + 64 + 512 nodes above the split at most
    std::size_t next_subtree = 0;
    walk_top(
        kRoot, 0, next_subtree,
        [&](const Subtree& subtree) {
          bytes.insert(bytes.end(), subtree.bytes.begin(), subtree.bytes.end());
          return subtree.shape;
        },
        [&](int depth, uint8_t mask, std::array<Shape, 8>& children, auto&& below) {
          return emit_inner(depth, mask, children, below, bytes);
        });
  }

  Shape emit(NodeRef ref, int depth, std::vector<char>& bytes) const {
    if (!storage_.has_children(ref)) return {true, max_likelihood(storage_.node(ref).log_odds)};
    std::array<Shape, 8> children{};
    return emit_inner(
        depth, storage_.child_mask(ref), children,
        [&](int i) { return children[i] = emit(storage_.child(ref, i), depth + 1, bytes); }, bytes);
  }

  /// An inner node's 2 bytes, its children's bytes (written by `below(i)`) after them.
  template <class Below>
  Shape emit_inner(int depth, uint8_t mask, std::array<Shape, 8>& children, Below&& below,
                   std::vector<char>& bytes) const {
    const std::size_t at = bytes.size();
    bytes.resize(at + 2);
    uint8_t bits[2] = {0, 0};
    // 2 bits a child, children 0-3 then 4-7: free leaf 01, occupied leaf 10, inner 11.
    for (int i = 0; i < 8; ++i) {
      if (!((mask >> i) & 1)) continue;
      below(i);
      const unsigned code = !children[i].leaf ? 3u : (tree_.is_occupied(children[i].value) ? 2u : 1u);
      bits[i / 4] |= static_cast<uint8_t>(code << (2 * (i % 4)));
    }
    if (depth > stop_depth_ && collapsible(mask, children)) {
      bytes.resize(at);  // a leaf now: its bytes and its children's go
      return {true, children[0].value};
    }
    bytes[at] = static_cast<char>(bits[0]);
    bytes[at + 1] = static_cast<char>(bits[1]);
    return {};
  }

  const Octree& tree_;
  const OctreeStorage& storage_;
  std::vector<Subtree> subtrees_;
  Collapses collapses_{};
  int stop_depth_ = 0;
};

}  // namespace

BinaryTreeBody binary_tree_body(const Octree& tree) { return BodyWriter(tree).write(); }

}  // namespace octoray::detail
