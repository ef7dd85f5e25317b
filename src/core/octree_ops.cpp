// SPDX-License-Identifier: BSD-3-Clause
// Whole-tree operations with OctoMap's semantics: prune, expand, max-likelihood,
// inner occupancy.
#include "core/octree_storage.hpp"

#include <algorithm>
#include <limits>

namespace octoray {

using detail::kNoChildren;
using detail::Node;
using detail::kRootArena;

namespace {
constexpr NodeRef kRootRef{kRootArena, 0};
}

bool detail::OctreeStorage::prune_node(NodeRef ref) {
  const Node& n = node(ref);
  if (n.children == kNoChildren) return false;
  Arena& arena = arenas[child_arena(ref)];
  const Node* kids = arena.block_nodes(n.children);
  if (!children_collapse(arena.masks[n.children], kids)) return false;
  const float value = kids[0].log_odds;
  arena.free_block(n.children);
  node(ref) = Node{value, kNoChildren};
  return true;
}

void detail::OctreeStorage::set_max_of_children(NodeRef ref) {
  const Node& n = node(ref);
  node(ref).log_odds =
      n.children == kNoChildren ? -std::numeric_limits<float>::max()
                                : max_child_log_odds(child_mask(ref), arenas[child_arena(ref)].block_nodes(n.children));
}

void detail::OctreeStorage::expand_node(NodeRef ref) {
  const float value = node(ref).log_odds;
  node(ref).children = arenas[child_arena(ref)].allocate_block(0xFF, value);
}

void detail::OctreeStorage::clear() {
  has_root = false;
  root = Node{};
  for (auto& arena : arenas) arena = detail::Arena{};
}

namespace {
// Visits the nodes at exactly `target_depth`, as OctoMap's level-wise recursions do.
template <class Fn>
void for_nodes_at_depth(detail::OctreeStorage& impl, NodeRef ref, int depth, int target_depth, Fn& fn) {
  if (depth == target_depth) {
    fn(ref);
    return;
  }
  const uint8_t mask = impl.child_mask(ref);
  for (int i = 0; i < 8; ++i)
    if ((mask >> i) & 1) for_nodes_at_depth(impl, impl.child(ref, i), depth + 1, target_depth, fn);
}
}  // namespace

void Octree::prune() {
  if (!impl_->has_root) return;
  for (int depth = kTreeDepth - 1; depth > 0; --depth) {
    unsigned pruned = 0;
    auto prune_one = [&](NodeRef ref) { pruned += impl_->prune_node(ref) ? 1 : 0; };
    for_nodes_at_depth(*impl_, kRootRef, 0, depth, prune_one);
    if (pruned == 0) break;  // OctoMap stops at the first level that prunes nothing
  }
}

void Octree::expand() {
  if (!impl_->has_root) return;
  // Top-down: expanding a node creates children that are expanded at the next depth.
  for (int depth = 0; depth < kTreeDepth; ++depth) {
    auto expand_one = [&](NodeRef ref) {
      if (!impl_->has_children(ref)) impl_->expand_node(ref);
    };
    for_nodes_at_depth(*impl_, kRootRef, 0, depth, expand_one);
  }
}

void Octree::to_max_likelihood() {
  if (!impl_->has_root) return;
  auto to_ml = [&](NodeRef ref) {
    float& value = impl_->node(ref).log_odds;
    value = is_occupied(value) ? params_.clamp_max : params_.clamp_min;
  };
  // Every node's value is replaced from its own value, so the visiting order is free.
  for (int depth = kTreeDepth; depth >= 0; --depth) for_nodes_at_depth(*impl_, kRootRef, 0, depth, to_ml);
}

namespace {
void update_inner_recursive(detail::OctreeStorage& impl, NodeRef ref) {
  if (!impl.has_children(ref)) return;
  const uint8_t mask = impl.child_mask(ref);
  for (int i = 0; i < 8; ++i)
    if ((mask >> i) & 1) update_inner_recursive(impl, impl.child(ref, i));
  impl.set_max_of_children(ref);
}
}  // namespace

void Octree::update_inner_occupancy() {
  if (impl_->has_root) update_inner_recursive(*impl_, kRootRef);
}

}  // namespace octoray
