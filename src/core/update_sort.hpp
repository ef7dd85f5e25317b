// SPDX-License-Identifier: BSD-3-Clause
// Host-side ordering of VoxelUpdate lists that arrive unordered (from the Vulkan
// stage's hash table): an LSD radix sort over only the bits that vary, and the dedup
// that merges lists of several table flushes, occupied winning.
#pragma once

#include "core/octree_update.hpp"

#include <vector>

namespace octoray::detail {

/// Sorts ascending; `scratch` is reused memory of the same size.
void radix_sort_updates(UpdateList& updates, UpdateList& scratch);

/// On sorted updates: keeps one update per key, occupied when any of them is.
void unique_occupied_wins(UpdateList& sorted_updates);

}  // namespace octoray::detail
