// SPDX-License-Identifier: BSD-3-Clause
#include "mls/cell_groups.hpp"

#include "mls/patch_update.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <climits>
#include <unordered_map>
#include <utility>

namespace octoray::detail {

namespace {

/// Tile index -> slot of the tiles a scan touches. A scan spans a small box of tiles, so a
/// dense table over that box answers each point in one read, where points in random order
/// would each pay a hash lookup; a scan spread over a huge box falls back to hashing.
class TileSlots {
 public:
  TileSlots(int32_t min_x, int32_t min_y, int32_t max_x, int32_t max_y) : min_x_(min_x), min_y_(min_y) {
    const int64_t width = int64_t{max_x} - min_x + 1, height = int64_t{max_y} - min_y + 1;
    if (width > 0 && height > 0 && width * height <= kMaxDenseTiles) {
      width_ = width;
      dense_.assign(static_cast<std::size_t>(width * height), kNone);
    }
  }

  /// The slot of `key`, and whether it was new (then `next` is its slot).
  std::pair<uint32_t, bool> find_or_insert(TileKey key, uint32_t next) {
    if (dense_.empty()) {
      const auto [it, inserted] = hashed_.try_emplace(key, next);
      return {it->second, inserted};
    }
    uint32_t& slot = dense_[static_cast<std::size_t>((int64_t{tile_y(key)} - min_y_) * width_ + (int64_t{tile_x(key)} - min_x_))];
    if (slot != kNone) return {slot, false};
    slot = next;
    return {next, true};
  }

 private:
  static constexpr int64_t kMaxDenseTiles = int64_t{1} << 20;
  static constexpr uint32_t kNone = UINT32_MAX;
  int32_t min_x_, min_y_;
  int64_t width_ = 0;
  std::vector<uint32_t> dense_;
  std::unordered_map<TileKey, uint32_t> hashed_;
};

struct TileBox {
  int32_t min_x = INT32_MAX, min_y = INT32_MAX, max_x = INT32_MIN, max_y = INT32_MIN;
  void add(TileKey key) {
    min_x = std::min(min_x, tile_x(key)), max_x = std::max(max_x, tile_x(key));
    min_y = std::min(min_y, tile_y(key)), max_y = std::max(max_y, tile_y(key));
  }
  void add(const TileBox& other) {
    min_x = std::min(min_x, other.min_x), max_x = std::max(max_x, other.max_x);
    min_y = std::min(min_y, other.min_y), max_y = std::max(max_y, other.max_y);
  }
};

}  // namespace

void group_by_tile(std::span<const Measurement> measurements, double inverse_resolution, CellGroups& groups) {
  const std::size_t n = measurements.size();
  constexpr uint16_t kNoCell = 0xFFFF;  // kTileCells < 0xFFFF
  // Every entry read below is written first, so resizing need not clear old contents.
  std::vector<uint16_t>& local = groups.work.local;
  std::vector<TileKey>& keys = groups.work.keys;
  std::vector<uint32_t>& slot = groups.work.slot;
  local.resize(n);
  keys.resize(n);
  slot.resize(n);
  groups.tile_keys.clear();
  const TileBox box = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096), TileBox{},
      [&](const auto& range, TileBox part) {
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
          part.add(keys[i]);
        }
        return part;
      },
      [](TileBox a, const TileBox& b) {
        a.add(b);
        return a;
      });
  TileSlots slot_of(box.min_x, box.min_y, box.max_x, box.max_y);
  // Counts go to tile_begin[slot + 1]; their prefix sums are then the tiles' first positions.
  groups.tile_begin.assign(1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (local[i] == kNoCell) continue;
    const auto [tile_slot, inserted] = slot_of.find_or_insert(keys[i], static_cast<uint32_t>(groups.tile_keys.size()));
    if (inserted) {
      groups.tile_begin.push_back(0);
      groups.tile_keys.push_back(keys[i]);
    }
    slot[i] = tile_slot;
    ++groups.tile_begin[tile_slot + 1];
  }
  for (std::size_t t = 1; t < groups.tile_begin.size(); ++t) groups.tile_begin[t] += groups.tile_begin[t - 1];
  std::vector<uint32_t>& fill = groups.work.fill;
  fill.assign(groups.tile_begin.begin(), groups.tile_begin.end() - 1);
  groups.ordered.resize(groups.tile_begin.back());
  groups.ordered_local.resize(groups.tile_begin.back());
  for (std::size_t i = 0; i < n; ++i) {
    if (local[i] == kNoCell) continue;
    const uint32_t position = fill[slot[i]]++;
    groups.ordered[position] = measurements[i];
    groups.ordered_local[position] = local[i];
  }
}

}  // namespace octoray::detail
