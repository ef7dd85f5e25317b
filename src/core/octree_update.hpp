// SPDX-License-Identifier: BSD-3-Clause
// Stage 3's input and entry point: the packed per-scan update format that stages 1-2
// produce, and the merge of one scan's updates into an Octree.
#pragma once

#include <octoray/key.hpp>
#include <octoray/octree.hpp>

#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <utility>
#include <vector>

namespace octoray::detail {

/// An update of one voxel from one scan: the key's Morton code shifted left by one, with
/// bit 0 set for a hit. Sorting these sorts by key in octree pre-order.
using VoxelUpdate = uint64_t;
inline VoxelUpdate make_update(const Key& key, bool occupied) {
  return (morton_code(key) << 1) | (occupied ? 1u : 0u);
}

/// std::allocator, except that resizing a vector leaves its new elements unwritten: update
/// lists are sized to their count and then filled, and zero-filling them first was a serial
/// pass over a scan's list (57 MB at Ouster 0.1 m), on a fresh process its first touch.
template <class T>
struct UnwrittenAllocator : std::allocator<T> {
  UnwrittenAllocator() = default;
  template <class U>
  UnwrittenAllocator(const UnwrittenAllocator<U>&) {}  // NOLINT: rebinding, as std::allocator
  template <class U>
  void construct(U* data) noexcept {
    ::new (static_cast<void*>(data)) U;
  }
  template <class U, class... Args>
  void construct(U* data, Args&&... args) {
    ::new (static_cast<void*>(data)) U(std::forward<Args>(args)...);
  }
};

/// A scan's voxel updates.
using UpdateList = std::vector<VoxelUpdate, UnwrittenAllocator<VoxelUpdate>>;

/// Applies one scan's sorted, unique updates: hits add `params.hit`, misses
/// `params.miss`, with OctoMap's clamping, early exit, expansion and pruning. Subtrees of
/// the root are updated in parallel (in the caller's task arena) when `parallel` is set.
/// With `lazy_eval`, as OctoMap's lazy_eval, inner nodes are neither pruned nor updated.
void apply_updates(Octree& tree, std::span<const VoxelUpdate> sorted_updates, bool parallel, bool lazy_eval = false);

}  // namespace octoray::detail
