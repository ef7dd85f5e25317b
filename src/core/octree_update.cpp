// SPDX-License-Identifier: BSD-3-Clause
// Stage 3: one scan's sorted unique updates merged into the tree. Updates arrive in
// pre-order, so consecutive ones share the walk from the root; each node on the walked
// paths is pruned or set to the max of its children once, when the walk leaves it.
// That ends in the same tree as OctoMap's per-update updateNode + prune (tests check it).
#include "core/octree_update.hpp"

#include "core/occupancy_update.hpp"
#include "core/octree_storage.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <vector>

namespace octoray::detail {

namespace {

constexpr int kTopShift = 1 + 3 * (kTreeDepth - 1);  ///< VoxelUpdate bits of the root's child

struct Frame {
  NodeRef ref;
  bool is_new = false;  ///< created by this walk: gets children, is never expanded
  bool dirty = false;   ///< an update below was applied: prune or take the max on leaving
};

int child_index(uint64_t morton, int depth) {
  return static_cast<int>((morton >> (3 * (kTreeDepth - 1 - depth))) & 7);
}

/// The frame's node is done with: prune it or take the max (not with lazy evaluation,
/// which leaves inner nodes to update_inner_occupancy()), then tell the parent.
void leave(OctreeStorage& impl, std::array<Frame, kTreeDepth + 1>& stack, int depth, bool lazy_eval) {
  Frame& frame = stack[depth];
  if (!frame.dirty) return;
  if (depth < kTreeDepth && !lazy_eval && !impl.prune_node(frame.ref)) impl.set_max_of_children(frame.ref);
  if (depth > 1) stack[depth - 1].dirty = true;
}

/// Applies the updates below one child of the root; returns whether anything changed.
/// With `changes`, appends each leaf created or flipped (Morton << 1 | created).
bool update_subtree(OctreeStorage& impl, const LogOddsParams& params, Frame top,
                    std::span<const VoxelUpdate> updates, bool lazy_eval,
                    std::vector<uint64_t>* changes) {
  std::array<Frame, kTreeDepth + 1> stack{};
  stack[1] = top;
  int depth = 1;  // depth of the deepest frame on the stack
  uint64_t previous = 0;
  for (std::size_t u = 0; u < updates.size(); ++u) {
    const uint64_t morton = updates[u] >> 1;
    const float delta = (updates[u] & 1) ? params.hit : params.miss;
    if (u > 0) {
      const int highest_differing_group = (63 - std::countl_zero(morton ^ previous)) / 3;
      const int shared_depth = kTreeDepth - 1 - highest_differing_group;
      for (; depth > shared_depth; --depth) leave(impl, stack, depth, lazy_eval);
    }
    previous = morton;

    bool applies = true;
    for (; depth < kTreeDepth; ++depth) {
      const NodeRef ref = stack[depth].ref;
      const int pos = child_index(morton, depth);
      const uint32_t arena = OctreeStorage::child_arena(ref);
      bool child_is_new = false;
      if (!impl.has_children(ref)) {
        if (!stack[depth].is_new) {
          // A pruned leaf covers the key: it is what OctoMap's search finds.
          if (at_bound(impl.node(ref).log_odds, delta, params)) {
            applies = false;
            break;
          }
          impl.expand_node(ref);
        } else {
          const uint32_t block = impl.arenas[arena].allocate_block(uint8_t(1u << pos), 0.0f);
          impl.node(ref).children = block;
          child_is_new = true;
        }
      } else if (!((impl.arenas[arena].masks[impl.node(ref).children] >> pos) & 1)) {
        impl.arenas[arena].masks[impl.node(ref).children] |= uint8_t(1u << pos);
        impl.node(impl.child(ref, pos)) = Node{};
        child_is_new = true;
      }
      stack[depth + 1] = Frame{impl.child(ref, pos), child_is_new, false};
    }
    if (applies) {
      Node& leaf = impl.node(stack[depth].ref);
      if (stack[depth].is_new || !at_bound(leaf.log_odds, delta, params)) {
        const bool was_occupied = leaf.log_odds >= params.occupied;
        leaf.log_odds = add_clamped(leaf.log_odds, delta, params);
        stack[depth].dirty = true;
        if (changes && (stack[depth].is_new || was_occupied != (leaf.log_odds >= params.occupied)))
          changes->push_back((morton << 1) | (stack[depth].is_new ? 1u : 0u));
      }
    }
  }
  for (; depth >= 1; --depth) leave(impl, stack, depth, lazy_eval);
  return stack[1].dirty;
}

}  // namespace

void apply_updates(Octree& tree, std::span<const VoxelUpdate> sorted_updates, bool parallel, bool lazy_eval) {
  if (sorted_updates.empty()) return;
  OctreeStorage& impl = OctreeAccess::storage(tree);
  const LogOddsParams& params = tree.params();
  const NodeRef root_ref{kRootArena, 0};
  if (!impl.has_root) {
    impl.has_root = true;
    impl.root = Node{};
  } else if (!impl.has_children(root_ref)) {
    // The whole tree is one pruned leaf: it changes only if some update passes its bound.
    const bool any_applies = std::any_of(sorted_updates.begin(), sorted_updates.end(), [&](VoxelUpdate u) {
      return !at_bound(impl.root.log_odds, (u & 1) ? params.hit : params.miss, params);
    });
    if (!any_applies) return;
    impl.expand_node(root_ref);
  }

  struct Part {
    Frame top;
    std::span<const VoxelUpdate> updates;
    bool changed = false;
  };
  std::vector<Part> parts;
  for (auto begin = sorted_updates.begin(); begin != sorted_updates.end();) {
    const uint64_t top_index = *begin >> kTopShift;
    const auto end = std::upper_bound(begin, sorted_updates.end(), top_index,
                                      [](uint64_t value, VoxelUpdate u) { return value < (u >> kTopShift); });
    const int pos = static_cast<int>(top_index);
    bool is_new = false;
    if (!impl.has_children(root_ref)) {  // only a root created just now has no children here
      impl.root.children = impl.arenas[kTopArena].allocate_block(uint8_t(1u << pos), 0.0f);
      is_new = true;
    } else if (!((impl.arenas[kTopArena].masks[impl.root.children] >> pos) & 1)) {
      impl.arenas[kTopArena].masks[impl.root.children] |= uint8_t(1u << pos);
      impl.node(impl.child(root_ref, pos)) = Node{};
      is_new = true;
    }
    parts.push_back(Part{Frame{impl.child(root_ref, pos), is_new, false},
                         std::span<const VoxelUpdate>(&*begin, static_cast<std::size_t>(end - begin))});
    begin = end;
  }

  // With change detection on, each part lists its leaves' changes (Morton << 1 | created).
  std::vector<std::vector<uint64_t>> leaf_changes(impl.changes.enabled ? parts.size() : 0);
  auto run = [&](std::size_t i) {
    parts[i].changed = update_subtree(impl, params, parts[i].top, parts[i].updates, lazy_eval,
                                      leaf_changes.empty() ? nullptr : &leaf_changes[i]);
  };
  if (parallel && parts.size() > 1) {
    // The root's subtrees differ several times in size (the sensor sits at a corner shared
    // by all 8): each thread that comes free takes the largest part not yet started, so the
    // last to finish are the small ones. Parts are disjoint, so the order is free.
    std::vector<std::size_t> largest_first(parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i) largest_first[i] = i;
    std::sort(largest_first.begin(), largest_first.end(),
              [&](std::size_t a, std::size_t b) { return parts[a].updates.size() > parts[b].updates.size(); });
    std::atomic<std::size_t> next{0};
    tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t) { run(largest_first[next++]); },
                      tbb::simple_partitioner());
  } else {
    for (std::size_t i = 0; i < parts.size(); ++i) run(i);
  }

  // Each key is updated once per scan, so the order in which changes are recorded is free.
  for (const auto& changes : leaf_changes)
    for (uint64_t change : changes) impl.changes.record(change >> 1, change & 1);

  const bool changed = std::any_of(parts.begin(), parts.end(), [](const Part& p) { return p.changed; });
  if (changed && !lazy_eval && !impl.prune_node(root_ref)) impl.set_max_of_children(root_ref);
}

}  // namespace octoray::detail
