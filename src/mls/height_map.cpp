// SPDX-License-Identifier: BSD-3-Clause
#include "mls/height_png.hpp"
#include "mls/tile_grid.hpp"

#include <octoray/height_map.hpp>
#include <octoray/io.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace octoray {

namespace {

/// A cell's running sum; count 0 marks a cell without points.
struct HeightSum {
  double sum_m = 0.0;
  uint32_t count = 0;
};
struct HeightTile {
  std::array<HeightSum, detail::kTileCells> cells{};
};

}  // namespace

namespace detail {
struct HeightGrid {
  TileMap<HeightTile> tiles;
};
}  // namespace detail

HeightMap::HeightMap(double resolution_m, double max_range_m)
    : resolution_m_(resolution_m), max_range_m_(max_range_m), grid_(std::make_unique<detail::HeightGrid>()) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw std::invalid_argument("height map resolution must be positive and finite");
  if (!std::isfinite(max_range_m)) throw std::invalid_argument("height map max range must be finite");
}
HeightMap::HeightMap(HeightMap&&) noexcept = default;
HeightMap& HeightMap::operator=(HeightMap&&) noexcept = default;
HeightMap::~HeightMap() = default;

CellIndex HeightMap::cell_of(double x_m, double y_m) const {
  const double inverse = 1.0 / resolution_m_;
  return CellIndex{detail::cell_coordinate(x_m, inverse), detail::cell_coordinate(y_m, inverse)};
}

void HeightMap::insert(const Scan& scan) {
  // Consecutive points of a scan mostly share a tile: keep the last one found.
  detail::TileKey last_key = 0;
  HeightTile* last_tile = nullptr;
  for (const Eigen::Vector3f& point : scan.points_world) {
    if (!point.allFinite()) continue;
    const Eigen::Vector3f offset = point - scan.origin_world;
    const auto range = static_cast<float>(std::sqrt(double(offset.squaredNorm())));
    if (max_range_m_ >= 0.0 && range > max_range_m_) continue;
    const CellIndex c = cell_of(point.x(), point.y());
    const detail::TileKey key = detail::tile_key(c);
    if (!last_tile || key != last_key) {
      last_tile = &grid_->tiles.get_or_create(key);
      last_key = key;
    }
    HeightSum& cell = last_tile->cells[detail::local_index(c)];
    if (cell.count == std::numeric_limits<uint32_t>::max()) continue;  // 4 G points: the mean is settled
    cell.sum_m += double(point.z());
    ++cell.count;
  }
}

std::optional<HeightCell> HeightMap::cell(CellIndex c) const {
  const HeightTile* tile = grid_->tiles.find(detail::tile_key(c));
  if (!tile) return std::nullopt;
  const HeightSum& sum = tile->cells[detail::local_index(c)];
  if (sum.count == 0) return std::nullopt;
  return HeightCell{sum.sum_m / sum.count, sum.count};
}

std::optional<HeightCell> HeightMap::at(double x_m, double y_m) const { return cell(cell_of(x_m, y_m)); }

void HeightMap::for_each_cell(const std::function<void(CellIndex, const HeightCell&)>& visit) const {
  for (const detail::TileKey key : grid_->tiles.sorted_keys()) {
    const HeightTile& tile = *grid_->tiles.find(key);
    for (uint32_t local = 0; local < detail::kTileCells; ++local)
      if (tile.cells[local].count != 0)
        visit(detail::cell_from(key, local),
              HeightCell{tile.cells[local].sum_m / tile.cells[local].count, tile.cells[local].count});
  }
}

std::size_t HeightMap::cell_count() const {
  std::size_t count = 0;
  for (const auto& [key, tile] : grid_->tiles)
    for (const HeightSum& c : tile->cells) count += c.count != 0;
  return count;
}

std::size_t HeightMap::memory_bytes() const {
  return sizeof(*this) + grid_->tiles.table_bytes() + grid_->tiles.size() * sizeof(HeightTile);
}

std::optional<std::pair<CellIndex, CellIndex>> HeightMap::cell_bounds() const {
  std::optional<std::pair<CellIndex, CellIndex>> bounds;
  for_each_cell([&](CellIndex c, const HeightCell&) { detail::widen_cell_bounds(bounds, c); });
  return bounds;
}

void write_height_png(const HeightMap& map, const std::filesystem::path& path) {
  detail::write_heights_png(path, "height map", map.cell_bounds(), [&](const auto& visit) {
    map.for_each_cell([&](CellIndex c, const HeightCell& cell) { visit(c, cell.mean_m); });
  });
}

}  // namespace octoray
