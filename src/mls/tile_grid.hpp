// SPDX-License-Identifier: BSD-3-Clause
// Cells are kept in square tiles hashed by tile index: the grid is unbounded, and memory
// is spent only where scans reached.
#pragma once

#include <octoray/mls.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace octoray::detail {

inline constexpr int kTileShift = 5;
inline constexpr int kTileEdge = 1 << kTileShift;
inline constexpr int kTileCells = kTileEdge * kTileEdge;

using TileKey = uint64_t;

inline TileKey tile_key(CellIndex cell) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(cell.y >> kTileShift)) << 32) |
         static_cast<uint32_t>(cell.x >> kTileShift);
}
inline int tile_x(TileKey key) { return static_cast<int32_t>(static_cast<uint32_t>(key)); }
inline int tile_y(TileKey key) { return static_cast<int32_t>(static_cast<uint32_t>(key >> 32)); }
/// Row-major index of the cell inside its tile.
inline uint32_t local_index(CellIndex cell) {
  return (static_cast<uint32_t>(cell.y & (kTileEdge - 1)) << kTileShift) |
         static_cast<uint32_t>(cell.x & (kTileEdge - 1));
}
inline CellIndex cell_from(TileKey key, uint32_t local) {
  return CellIndex{tile_x(key) * kTileEdge + static_cast<int32_t>(local & (kTileEdge - 1)),
                   tile_y(key) * kTileEdge + static_cast<int32_t>(local >> kTileShift)};
}

/// floor(coordinate / resolution), computed as coordinate * (1 / resolution) in double
/// and saturated to the int32 range so that far-away points cannot overflow.
inline int32_t cell_coordinate(double coordinate_m, double inverse_resolution) {
  const double scaled = std::floor(coordinate_m * inverse_resolution);
  return static_cast<int32_t>(std::clamp(scaled, -2147483648.0, 2147483647.0));
}

/// Widens `bounds` (the smallest and largest cell seen so far, none yet when empty) to
/// take in `cell`: what each map's cell_bounds() folds over its cells.
inline void widen_cell_bounds(std::optional<std::pair<CellIndex, CellIndex>>& bounds, CellIndex cell) {
  if (!bounds) {
    bounds.emplace(cell, cell);
    return;
  }
  bounds->first = CellIndex{std::min(bounds->first.x, cell.x), std::min(bounds->first.y, cell.y)};
  bounds->second = CellIndex{std::max(bounds->second.x, cell.x), std::max(bounds->second.y, cell.y)};
}

/// Tiles of type T by key; iteration order is made deterministic by sorted_keys().
template <class T>
class TileMap {
 public:
  T* find(TileKey key) const {
    const auto it = tiles_.find(key);
    return it == tiles_.end() ? nullptr : it->second.get();
  }
  T& get_or_create(TileKey key) {
    auto& slot = tiles_[key];
    if (!slot) slot = std::make_unique<T>();
    return *slot;
  }
  /// Keys ordered by tile y, then tile x.
  std::vector<TileKey> sorted_keys() const {
    std::vector<TileKey> keys;
    keys.reserve(tiles_.size());
    for (const auto& [key, tile] : tiles_) keys.push_back(key);
    std::sort(keys.begin(), keys.end(), [](TileKey a, TileKey b) {
      return tile_y(a) != tile_y(b) ? tile_y(a) < tile_y(b) : tile_x(a) < tile_x(b);
    });
    return keys;
  }
  std::size_t size() const { return tiles_.size(); }
  /// Bytes of the hash table itself (buckets and nodes), not of the tiles.
  std::size_t table_bytes() const {
    return tiles_.bucket_count() * sizeof(void*) +
           tiles_.size() * (sizeof(TileKey) + sizeof(std::unique_ptr<T>) + 2 * sizeof(void*));
  }
  auto begin() const { return tiles_.begin(); }
  auto end() const { return tiles_.end(); }

 private:
  std::unordered_map<TileKey, std::unique_ptr<T>> tiles_;
};

}  // namespace octoray::detail
