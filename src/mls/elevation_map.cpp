// SPDX-License-Identifier: BSD-3-Clause
#include "mls/cell_groups.hpp"
#include "mls/patch_update.hpp"

#include <octoray/elevation.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <stdexcept>

namespace octoray {

namespace {

/// variance 0 marks an unknown cell: measured variances are positive.
struct ElevationTile {
  std::array<ElevationCell, detail::kTileCells> cells{};
};

void fuse(ElevationCell& cell, const Measurement& m) {
  if (cell.variance_m2 == 0.0f) cell = ElevationCell{m.z_m, m.variance_m2};
  else detail::kalman_fuse(cell.mean_m, cell.variance_m2, m.z_m, m.variance_m2);
}

}  // namespace

namespace detail {
struct ElevationGrid {
  TileMap<ElevationTile> tiles;
  CellGroups groups;  ///< the last insert's, kept for its buffers (as MlsGrid's)
};
}  // namespace detail

ElevationMap::ElevationMap(double resolution_m)
    : resolution_m_(resolution_m), grid_(std::make_unique<detail::ElevationGrid>()) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("elevation map resolution must be positive");
}
ElevationMap::ElevationMap(ElevationMap&&) noexcept = default;
ElevationMap& ElevationMap::operator=(ElevationMap&&) noexcept = default;
ElevationMap::~ElevationMap() = default;

void ElevationMap::insert(std::span<const Measurement> measurements, MlsBackend backend) {
  const double inverse = 1.0 / resolution_m_;
  if (backend == MlsBackend::serial) {
    for (const Measurement& m : measurements) {
      if (!detail::usable(m)) continue;
      const CellIndex c{detail::cell_coordinate(m.x_m, inverse), detail::cell_coordinate(m.y_m, inverse)};
      fuse(grid_->tiles.get_or_create(detail::tile_key(c)).cells[detail::local_index(c)], m);
    }
    return;
  }
  detail::CellGroups& groups = grid_->groups;
  detail::group_by_tile(measurements, inverse, groups);
  std::vector<ElevationTile*> tiles;
  for (const detail::TileKey key : groups.tile_keys) tiles.push_back(&grid_->tiles.get_or_create(key));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& range) {
    std::vector<Measurement> scratch;
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      detail::for_each_cell_group(groups, t, scratch, [&](uint32_t local, std::span<const Measurement> cell) {
        for (const Measurement& m : cell) fuse(tiles[t]->cells[local], m);
      });
    }
  });
}

std::optional<ElevationCell> ElevationMap::cell(CellIndex cell) const {
  const ElevationTile* tile = grid_->tiles.find(detail::tile_key(cell));
  if (!tile || tile->cells[detail::local_index(cell)].variance_m2 == 0.0f) return std::nullopt;
  return tile->cells[detail::local_index(cell)];
}

CellIndex ElevationMap::cell_of(double x_m, double y_m) const {
  const double inverse = 1.0 / resolution_m_;
  return CellIndex{detail::cell_coordinate(x_m, inverse), detail::cell_coordinate(y_m, inverse)};
}

std::optional<ElevationCell> ElevationMap::at(double x_m, double y_m) const { return cell(cell_of(x_m, y_m)); }

void ElevationMap::for_each_cell(const std::function<void(CellIndex, const ElevationCell&)>& visit) const {
  for (const detail::TileKey key : grid_->tiles.sorted_keys()) {
    const ElevationTile& tile = *grid_->tiles.find(key);
    for (uint32_t local = 0; local < detail::kTileCells; ++local)
      if (tile.cells[local].variance_m2 != 0.0f) visit(detail::cell_from(key, local), tile.cells[local]);
  }
}

std::size_t ElevationMap::cell_count() const {
  std::size_t count = 0;
  for (const auto& [key, tile] : grid_->tiles)
    for (const ElevationCell& c : tile->cells) count += c.variance_m2 != 0.0f;
  return count;
}

std::size_t ElevationMap::memory_bytes() const {
  return sizeof(*this) + grid_->tiles.table_bytes() + grid_->tiles.size() * sizeof(ElevationTile);
}

std::optional<std::pair<CellIndex, CellIndex>> ElevationMap::cell_bounds() const {
  std::optional<std::pair<CellIndex, CellIndex>> bounds;
  for_each_cell([&](CellIndex c, const ElevationCell&) { detail::widen_cell_bounds(bounds, c); });
  return bounds;
}

std::string_view to_string(ExtendedClass extended_class) {
  switch (extended_class) {
    case ExtendedClass::unknown: return "unknown";
    case ExtendedClass::seen_from_above: return "seen-from-above";
    case ExtendedClass::vertical: return "vertical";
    case ExtendedClass::gap: return "gap";
  }
  return "?";
}

ExtendedCell extended_cell(const MlsMap& map, CellIndex cell, std::optional<double> robot_height_m) {
  const auto patches = map.patches(cell);
  if (patches.empty()) return {};
  const double robot_height = robot_height_m.value_or(map.config().robot_height_m);
  const Patch& lowest = patches.front();
  if (patches.size() > 1 && double(patches[1].bottom_m()) - lowest.mean_m > robot_height)
    return ExtendedCell{ExtendedClass::gap, lowest.mean_m};
  const Patch& top = patches.back();
  if (patches.size() > 1 || top.vertical()) return ExtendedCell{ExtendedClass::vertical, top.mean_m};
  return ExtendedCell{ExtendedClass::seen_from_above, top.mean_m};
}

}  // namespace octoray
