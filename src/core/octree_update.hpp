// SPDX-License-Identifier: BSD-3-Clause
// Stage 3's input and entry point: the packed per-scan update format that stages 1-2
// produce, and the merge of one scan's updates into an Octree.
#pragma once

#include <octoray/key.hpp>
#include <octoray/octree.hpp>

#include <cstdint>
#include <span>

namespace octoray::detail {

/// An update of one voxel from one scan: the key's Morton code shifted left by one, with
/// bit 0 set for a hit. Sorting these sorts by key in octree pre-order.
using VoxelUpdate = uint64_t;
inline VoxelUpdate make_update(const Key& key, bool occupied) {
  return (morton_code(key) << 1) | (occupied ? 1u : 0u);
}

/// Applies one scan's sorted, unique updates: hits add `params.hit`, misses
/// `params.miss`, with OctoMap's clamping, early exit, expansion and pruning. Subtrees of
/// the root are updated in parallel (in the caller's task arena) when `parallel` is set.
/// With `lazy_eval`, as OctoMap's lazy_eval, inner nodes are neither pruned nor updated.
void apply_updates(Octree& tree, std::span<const VoxelUpdate> sorted_updates, bool parallel, bool lazy_eval = false);

}  // namespace octoray::detail
