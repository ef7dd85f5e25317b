// SPDX-License-Identifier: BSD-3-Clause
// Groups a scan's measurements by tile and then by cell, keeping scan order inside each
// cell, so that cells can be updated in parallel and still see their measurements in the
// order the serial update applies them.
#pragma once

#include "mls/tile_grid.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <vector>

namespace octoray::detail {

struct CellGroups {
  std::vector<TileKey> tile_keys;      ///< touched tiles, in order of first appearance
  std::vector<uint32_t> tile_begin;    ///< tile t owns ordered[tile_begin[t], tile_begin[t+1])
  /// Copies of the usable measurements grouped by tile, scan order kept per tile, and the
  /// local cell of each: a tile's update then reads its measurements from one short run of
  /// memory instead of from all over the scan.
  std::vector<Measurement> ordered;
  std::vector<uint16_t> ordered_local;

  /// Per measurement while grouping: its local cell (or none), tile and tile slot. Kept
  /// with the groups so that a map inserting scan after scan reuses warm memory: fresh
  /// buffers of a scan's size come from mmap and fault in every page each time.
  struct Work {
    std::vector<uint16_t> local;
    std::vector<TileKey> keys;
    std::vector<uint32_t> slot;
    std::vector<uint32_t> fill;
  } work;
};

/// Groups the usable measurements (see patch_update.hpp) by tile into `groups`, whose
/// buffers are reused; counting sort, O(n).
void group_by_tile(std::span<const Measurement> measurements, double inverse_resolution, CellGroups& groups);

inline CellGroups group_by_tile(std::span<const Measurement> measurements, double inverse_resolution) {
  CellGroups groups;
  group_by_tile(measurements, inverse_resolution, groups);
  return groups;
}

inline constexpr uint32_t kSortBelow = 256;

/// Calls visit(local, measurements) for each cell of tile `tile` that has measurements,
/// cells in local order, measurements in scan order. `scratch` is reused between calls.
template <class Visit>
void for_each_cell_group(const CellGroups& groups, std::size_t tile, std::vector<Measurement>& scratch,
                         Visit&& visit) {
  const uint32_t begin = groups.tile_begin[tile], end = groups.tile_begin[tile + 1];
  const uint32_t n = end - begin;
  scratch.resize(n);
  if (n < kSortBelow) {
    // Few measurements: sorting (cell, position) beats passes over all cells of the tile.
    // Positions are unique, so the unstable sort keeps scan order within a cell.
    std::array<uint64_t, kSortBelow> keys;
    for (uint32_t i = 0; i < n; ++i) keys[i] = (uint64_t{groups.ordered_local[begin + i]} << 32) | i;
    std::sort(keys.begin(), keys.begin() + n);
    for (uint32_t i = 0; i < n; ++i) scratch[i] = groups.ordered[begin + static_cast<uint32_t>(keys[i])];
    for (uint32_t i = 0; i < n;) {
      uint32_t j = i + 1;
      while (j < n && (keys[j] >> 32) == (keys[i] >> 32)) ++j;
      visit(static_cast<uint32_t>(keys[i] >> 32), std::span<const Measurement>(scratch.data() + i, j - i));
      i = j;
    }
    return;
  }
  std::array<uint32_t, kTileCells + 1> start{};
  for (uint32_t i = begin; i < end; ++i) ++start[groups.ordered_local[i] + 1];
  for (int c = 0; c < kTileCells; ++c) start[c + 1] += start[c];
  std::array<uint32_t, kTileCells> fill;
  std::copy(start.begin(), start.end() - 1, fill.begin());
  for (uint32_t i = begin; i < end; ++i) scratch[fill[groups.ordered_local[i]]++] = groups.ordered[i];
  for (uint32_t c = 0; c < kTileCells; ++c) {
    if (start[c] == start[c + 1]) continue;
    visit(c, std::span<const Measurement>(scratch.data() + start[c], start[c + 1] - start[c]));
  }
}

}  // namespace octoray::detail
