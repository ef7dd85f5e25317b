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
  std::vector<uint32_t> tile_begin;    ///< tile t owns order[tile_begin[t], tile_begin[t+1])
  std::vector<uint32_t> order;         ///< measurement indices, scan order kept per tile
  std::vector<uint16_t> local;         ///< local cell of each measurement (kNoCell: skipped)
  static constexpr uint16_t kNoCell = 0xFFFF;
};

/// Groups the usable measurements (see patch_update.hpp) by tile; counting sort, O(n).
CellGroups group_by_tile(std::span<const Measurement> measurements, double inverse_resolution);

inline constexpr uint32_t kSortBelow = 256;

/// Calls visit(local, indices) for each cell of tile `tile` that has measurements, cells
/// in local order, indices in scan order. `scratch` is reused between calls.
template <class Visit>
void for_each_cell_group(const CellGroups& groups, std::size_t tile, std::vector<uint32_t>& scratch,
                         Visit&& visit) {
  const uint32_t begin = groups.tile_begin[tile], end = groups.tile_begin[tile + 1];
  if (end - begin < kSortBelow) {
    // Few measurements: sorting (cell, index) beats passes over all cells of the tile.
    // Indices are unique, so the unstable sort keeps scan order within a cell.
    std::array<uint64_t, kSortBelow> keys;
    const uint32_t n = end - begin;
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t index = groups.order[begin + i];
      keys[i] = (uint64_t{groups.local[index]} << 32) | index;
    }
    std::sort(keys.begin(), keys.begin() + n);
    scratch.resize(n);
    for (uint32_t i = 0; i < n; ++i) scratch[i] = static_cast<uint32_t>(keys[i]);
    for (uint32_t i = 0; i < n;) {
      uint32_t j = i + 1;
      while (j < n && (keys[j] >> 32) == (keys[i] >> 32)) ++j;
      visit(static_cast<uint32_t>(keys[i] >> 32), std::span<const uint32_t>(scratch.data() + i, j - i));
      i = j;
    }
    return;
  }
  std::array<uint32_t, kTileCells + 1> start{};
  for (uint32_t i = begin; i < end; ++i) ++start[groups.local[groups.order[i]] + 1];
  for (int c = 0; c < kTileCells; ++c) start[c + 1] += start[c];
  std::array<uint32_t, kTileCells> fill;
  std::copy(start.begin(), start.end() - 1, fill.begin());
  scratch.resize(end - begin);
  for (uint32_t i = begin; i < end; ++i) {
    const uint32_t index = groups.order[i];
    scratch[fill[groups.local[index]]++] = index;
  }
  for (uint32_t c = 0; c < kTileCells; ++c) {
    if (start[c] == start[c + 1]) continue;
    visit(c, std::span<const uint32_t>(scratch.data() + start[c], start[c + 1] - start[c]));
  }
}

}  // namespace octoray::detail
