// SPDX-License-Identifier: BSD-3-Clause
#include "mls/cell_groups.hpp"

#include "mls/patch_update.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <unordered_map>

namespace octoray::detail {

CellGroups group_by_tile(std::span<const Measurement> measurements, double inverse_resolution) {
  const std::size_t n = measurements.size();
  CellGroups groups;
  constexpr uint16_t kNoCell = 0xFFFF;  // kTileCells < 0xFFFF
  std::vector<uint16_t> local(n);
  std::vector<TileKey> keys(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const Measurement& m = measurements[i];
      if (!usable(m)) {
        local[i] = kNoCell;
        continue;
      }
      const CellIndex cell{cell_coordinate(m.x_m, inverse_resolution),
                           cell_coordinate(m.y_m, inverse_resolution)};
      keys[i] = tile_key(cell);
      local[i] = static_cast<uint16_t>(local_index(cell));
    }
  });
  // Consecutive points of a scan mostly share a tile: remember the last one.
  std::unordered_map<TileKey, uint32_t> slot_of;
  std::vector<uint32_t> slot(n);
  std::vector<uint32_t> counts;
  TileKey last_key = 0;
  uint32_t last_slot = UINT32_MAX;
  for (std::size_t i = 0; i < n; ++i) {
    if (local[i] == kNoCell) continue;
    if (last_slot == UINT32_MAX || keys[i] != last_key) {
      const auto [it, inserted] = slot_of.try_emplace(keys[i], static_cast<uint32_t>(counts.size()));
      if (inserted) {
        counts.push_back(0);
        groups.tile_keys.push_back(keys[i]);
      }
      last_key = keys[i];
      last_slot = it->second;
    }
    slot[i] = last_slot;
    ++counts[last_slot];
  }
  groups.tile_begin.assign(counts.size() + 1, 0);
  for (std::size_t t = 0; t < counts.size(); ++t) groups.tile_begin[t + 1] = groups.tile_begin[t] + counts[t];
  std::vector<uint32_t> fill(groups.tile_begin.begin(), groups.tile_begin.end() - 1);
  groups.ordered.resize(groups.tile_begin.back());
  groups.ordered_local.resize(groups.tile_begin.back());
  for (std::size_t i = 0; i < n; ++i) {
    if (local[i] == kNoCell) continue;
    const uint32_t position = fill[slot[i]]++;
    groups.ordered[position] = measurements[i];
    groups.ordered_local[position] = local[i];
  }
  return groups;
}

}  // namespace octoray::detail
