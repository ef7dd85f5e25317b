// SPDX-License-Identifier: BSD-3-Clause
// Leaf iteration with OctoMap's leaf_bbx_iterator rules: a stack of pending nodes whose
// children are pushed 7 to 0 (so they come out in pre-order), a child kept when its key
// range overlaps the box by OctoMap's test, a node at the maximum depth taken as a leaf.
#include "core/octree_storage.hpp"

#include <stdexcept>
#include <string>

namespace octoray {

namespace {
int checked_max_depth(int max_depth) {
  if (max_depth < 0 || max_depth > kTreeDepth)
    throw std::invalid_argument("maximum depth must be 0 (all) to 16 (got " + std::to_string(max_depth) + ")");
  return max_depth == 0 ? kTreeDepth : max_depth;
}
}  // namespace

LeafIterator::LeafIterator(const Octree& tree, const KeyBox& box, int max_depth)
    : tree_(&tree), box_(box), max_depth_(checked_max_depth(max_depth)) {
  if (const auto root = tree.root()) {
    const auto centre = static_cast<uint16_t>(kTreeMaxVal);
    stack_.push_back(Pending{*root, Key{centre, centre, centre}, 0});  // the root is never tested
    settle();
  }
}

LeafIterator& LeafIterator::operator++() {
  stack_.pop_back();
  settle();
  return *this;
}

void LeafIterator::settle() {
  const detail::OctreeStorage& impl = detail::OctreeAccess::storage(*tree_);
  while (!stack_.empty() && stack_.back().depth < max_depth_ && impl.has_children(stack_.back().ref)) {
    const Pending top = stack_.back();
    stack_.pop_back();
    const int depth = top.depth + 1;
    const int offset = kTreeMaxVal >> depth;  // half the child's edge in keys (0 at depth 16)
    const uint8_t mask = impl.child_mask(top.ref);
    for (int i = 7; i >= 0; --i) {
      if (!((mask >> i) & 1)) continue;
      int child_key[3];
      bool overlaps = true;
      for (int axis = 0; axis < 3; ++axis) {
        const int parent = top.key[axis];
        child_key[axis] = ((i >> axis) & 1) ? parent + offset : parent - offset - (offset ? 0 : 1);
        // OctoMap compares with the child's centre +- half its edge, both ends included.
        overlaps = overlaps && box_.min[axis] <= child_key[axis] + offset && box_.max[axis] >= child_key[axis] - offset;
      }
      if (!overlaps) continue;
      stack_.push_back(Pending{impl.child(top.ref, i),
                               Key{uint16_t(child_key[0]), uint16_t(child_key[1]), uint16_t(child_key[2])}, depth});
    }
  }
  if (stack_.empty()) return;
  const Pending& leaf = stack_.back();
  current_.key = leaf.key;
  current_.depth = leaf.depth;
  current_.center_m = tree_->key_to_coord(leaf.key, leaf.depth);
  current_.size_m = tree_->node_size_m(leaf.depth);
  current_.log_odds = impl.node(leaf.ref).log_odds;
  current_.ref = leaf.ref;
}

LeafRange Octree::leaves(int max_depth) const { return leaves_in(KeyBox{}, max_depth); }

LeafRange Octree::leaves_in(const KeyBox& box, int max_depth) const {
  return LeafRange(LeafIterator(*this, box, max_depth));
}

LeafRange Octree::leaves_in(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m, int max_depth) const {
  checked_max_depth(max_depth);
  const auto min_key = coord_to_key(min_m);
  const auto max_key = coord_to_key(max_m);
  if (!min_key || !max_key) return LeafRange(LeafIterator());
  return leaves_in(KeyBox{*min_key, *max_key}, max_depth);
}

}  // namespace octoray
