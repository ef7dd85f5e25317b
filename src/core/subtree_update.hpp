// SPDX-License-Identifier: BSD-3-Clause
// Stage 3's walk below one node: sorted unique updates that share the walk from the node,
// each node on the walked paths pruned or set to the max of its children once, when the
// walk leaves it. That ends in OctoMap's per-update updateNode + prune tree (tests check).
// Every node below a root child and its children live in that child's arena, so the walk
// reads them straight from its blocks (`Blocks`: ArenaBlocks for one thread, or
// SharedBlocks::Taker where threads share the arena) instead of through NodeRef.
#pragma once

#include "core/occupancy_update.hpp"
#include "core/octree_storage.hpp"
#include "core/octree_update.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <span>
#include <vector>

namespace octoray::detail {

/// One arena's blocks, for the one thread that updates it.
struct ArenaBlocks {
  Arena& arena;
  Node* nodes(uint32_t block) { return arena.block_nodes(block); }
  uint8_t& mask(uint32_t block) { return arena.masks[block]; }
  uint32_t allocate(uint8_t mask, float log_odds) { return arena.allocate_block(mask, log_odds); }
  void free(uint32_t block) { arena.free_block(block); }
};

/// OctoMap's pruneNode, else its updateOccupancyChildren, for a node with children.
template <class Blocks>
void prune_or_take_max(Blocks& blocks, Node& node) {
  const uint32_t block = node.children;
  const uint8_t mask = blocks.mask(block);
  const Node* kids = blocks.nodes(block);
  if (children_collapse(mask, kids)) {
    const float value = kids[0].log_odds;
    blocks.free(block);
    node = Node{value, kNoChildren};
    return;
  }
  node.log_odds = max_child_log_odds(mask, kids);
}

/// Applies `updates`, all below `top` (a node at `top_depth` < 15 whose children are in
/// `blocks`; `top_is_new` if made by this scan), and prunes or maxes `top` too unless
/// `lazy_eval`. Returns whether any update applied. `top` must not move while the walk
/// runs: a root child (its block is in the root's arena) or a node of a SharedBlocks arena.
/// With `changes`, appends each leaf created or flipped (Morton << 1 | created).
template <class Blocks>
bool update_subtree(Blocks& blocks, const LogOddsParams& tree_params, Node& top, int top_depth, bool top_is_new,
                    std::span<const VoxelUpdate> updates, bool lazy_eval, std::vector<uint64_t>* changes) {
  struct Frame {
    uint32_t node;        ///< block * 8 + child, below `top`
    bool is_new = false;  ///< created by this walk: gets children, is never expanded
    bool dirty = false;   ///< an update below was applied: prune or take the max on leaving
  };
  // A copy: stores to nodes' floats could alias the caller's, which would be read again.
  const LogOddsParams params = tree_params;
  std::array<Frame, kTreeDepth + 1> stack{};
  stack[top_depth].is_new = top_is_new;
  // Indices, not pointers: a single-thread arena's chunk moves when it grows.
  auto node_at = [&](int depth) -> Node& {
    return depth == top_depth ? top : blocks.nodes(stack[depth].node >> 3)[stack[depth].node & 7];
  };
  auto leave = [&](int depth) {
    if (!stack[depth].dirty) return;
    if (!lazy_eval) prune_or_take_max(blocks, node_at(depth));
    if (depth > top_depth) stack[depth - 1].dirty = true;
  };

  // Most updates share their depth-15 parent with the one before (80 % at Ouster 0.1 m):
  // a run of them is applied below that parent without pushing a frame for each leaf.
  constexpr int kParentDepth = kTreeDepth - 1;
  int depth = top_depth;  // depth of the deepest frame on the stack
  uint64_t previous = updates.empty() ? 0 : updates[0] >> 1;
  for (std::size_t u = 0; u < updates.size();) {
    uint64_t morton = updates[u] >> 1;
    float delta = (updates[u] & 1) ? params.hit : params.miss;
    if (morton != previous) {
      const int highest_differing_group = (63 - std::countl_zero(morton ^ previous)) / 3;
      const int shared_depth = kTreeDepth - 1 - highest_differing_group;
      for (; depth > shared_depth; --depth) leave(depth);
    }
    previous = morton;

    bool applies = true;
    for (; depth < kParentDepth; ++depth) {
      Node& node = node_at(depth);
      const int pos = static_cast<int>((morton >> (3 * (kTreeDepth - 1 - depth))) & 7);
      uint32_t block = node.children;
      bool child_is_new = false;
      if (block == kNoChildren) {
        if (!stack[depth].is_new) {
          // A pruned leaf covers the key: it is what OctoMap's search finds.
          if (at_bound(node.log_odds, delta, params)) {
            applies = false;
            break;
          }
          block = blocks.allocate(0xFF, node.log_odds);  // expand
        } else {
          block = blocks.allocate(uint8_t(1u << pos), 0.0f);
          child_is_new = true;
        }
        node_at(depth).children = block;  // `node` moved if its chunk grew
      } else if (uint8_t& mask = blocks.mask(block); !((mask >> pos) & 1)) {
        mask |= uint8_t(1u << pos);
        blocks.nodes(block)[pos] = Node{};
        child_is_new = true;
      }
      stack[depth + 1] = Frame{block * 8 + static_cast<uint32_t>(pos), child_is_new, false};
    }
    if (!applies) {
      ++u;
      continue;
    }

    // The run of updates below this depth-15 parent.
    Frame& parent = stack[kParentDepth];
    const uint64_t parent_code = morton >> 3;
    uint32_t block = node_at(kParentDepth).children;
    Node* leaves = block == kNoChildren ? nullptr : blocks.nodes(block);
    while (true) {
      const int pos = static_cast<int>(morton & 7);
      bool leaf_is_new = false;
      if (leaves == nullptr) {
        Node& node = node_at(kParentDepth);
        if (parent.is_new) {
          block = blocks.allocate(uint8_t(1u << pos), 0.0f);
          leaf_is_new = true;
        } else if (!at_bound(node.log_odds, delta, params)) {
          block = blocks.allocate(0xFF, node.log_odds);  // expand the pruned leaf
        }
        if (block != kNoChildren) {
          node_at(kParentDepth).children = block;  // `node` moved if its chunk grew
          leaves = blocks.nodes(block);
        }
      } else if (uint8_t& mask = blocks.mask(block); !((mask >> pos) & 1)) {
        mask |= uint8_t(1u << pos);
        leaves[pos] = Node{};
        leaf_is_new = true;
      }
      if (leaves != nullptr && (leaf_is_new || !at_bound(leaves[pos].log_odds, delta, params))) {
        Node& leaf = leaves[pos];
        const bool was_occupied = leaf.log_odds >= params.occupied;
        leaf.log_odds = add_clamped(leaf.log_odds, delta, params);
        parent.dirty = true;
        if (changes && (leaf_is_new || was_occupied != (leaf.log_odds >= params.occupied)))
          changes->push_back((morton << 1) | (leaf_is_new ? 1u : 0u));
      }
      previous = morton;
      if (++u == updates.size() || (updates[u] >> 4) != parent_code) break;
      morton = updates[u] >> 1;
      delta = (updates[u] & 1) ? params.hit : params.miss;
    }
  }
  for (; depth >= top_depth; --depth) leave(depth);
  return stack[top_depth].dirty;
}

}  // namespace octoray::detail
