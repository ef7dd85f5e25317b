// SPDX-License-Identifier: BSD-3-Clause
#include "mls/cell_groups.hpp"
#include "mls/patch_tile.hpp"
#include "mls/patch_update.hpp"

#include <octoray/mls.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstring>
#include <stdexcept>

namespace octoray {

namespace detail {
struct MlsGrid {
  TileMap<PatchTile> tiles;
  CellGroups groups;  ///< the last insert's, kept for its buffers
};
}  // namespace detail

MlsMap::MlsMap(const MlsConfig& config) : config_(config), grid_(std::make_unique<detail::MlsGrid>()) {
  validate(config);
}
MlsMap::MlsMap(const MlsMap& other) : config_(other.config_), grid_(std::make_unique<detail::MlsGrid>()) {
  for (const auto& [key, tile] : other.grid_->tiles) grid_->tiles.get_or_create(key) = *tile;
}
MlsMap& MlsMap::operator=(const MlsMap& other) {
  if (this != &other) *this = MlsMap(other);
  return *this;
}
MlsMap::MlsMap(MlsMap&&) noexcept = default;
MlsMap& MlsMap::operator=(MlsMap&&) noexcept = default;
MlsMap::~MlsMap() = default;

CellIndex MlsMap::cell_of(double x_m, double y_m) const {
  const double inverse = 1.0 / config_.resolution_m;
  return CellIndex{detail::cell_coordinate(x_m, inverse), detail::cell_coordinate(y_m, inverse)};
}

std::pair<double, double> MlsMap::cell_centre(CellIndex cell) const {
  return {(cell.x + 0.5) * config_.resolution_m, (cell.y + 0.5) * config_.resolution_m};
}

std::span<const Patch> MlsMap::patches(CellIndex cell) const {
  const detail::PatchTile* tile = grid_->tiles.find(detail::tile_key(cell));
  return tile ? tile->get(detail::local_index(cell)) : std::span<const Patch>{};
}

void MlsMap::set_patches(CellIndex cell, std::span<const Patch> patches) {
  grid_->tiles.get_or_create(detail::tile_key(cell)).set(detail::local_index(cell), patches);
}

void MlsMap::insert(const Scan& scan, MlsBackend backend) {
  const std::vector<Measurement> measurements = to_measurements(scan, config_);
  insert(measurements, backend);
}

void MlsMap::insert(std::span<const Measurement> measurements, MlsBackend backend) {
  const detail::PatchRules rules(config_);
  std::vector<Patch> patches;
  if (backend == MlsBackend::serial) {
    for (const Measurement& m : measurements) {
      if (!detail::usable(m)) continue;
      const CellIndex cell = cell_of(m.x_m, m.y_m);
      detail::PatchTile& tile = grid_->tiles.get_or_create(detail::tile_key(cell));
      const auto current = tile.get(detail::local_index(cell));
      patches.assign(current.begin(), current.end());
      detail::update_cell(patches, m.z_m, m.variance_m2, rules);
      tile.set(detail::local_index(cell), patches);
    }
    return;
  }
  detail::CellGroups& groups = grid_->groups;
  detail::group_by_tile(measurements, 1.0 / config_.resolution_m, groups);
  std::vector<detail::PatchTile*> tiles;
  tiles.reserve(groups.tile_keys.size());
  for (const detail::TileKey key : groups.tile_keys) tiles.push_back(&grid_->tiles.get_or_create(key));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& range) {
    std::vector<Measurement> scratch;
    std::vector<Patch> cell_patches;
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      detail::for_each_cell_group(groups, t, scratch, [&](uint32_t local, std::span<const Measurement> cell) {
        const auto current = tiles[t]->get(local);
        cell_patches.assign(current.begin(), current.end());
        for (const Measurement& m : cell) detail::update_cell(cell_patches, m.z_m, m.variance_m2, rules);
        tiles[t]->set(local, cell_patches);
      });
    }
  });
}

MlsMap MlsMap::from_cloud(std::span<const Measurement> measurements, const MlsConfig& config) {
  MlsMap map(config);
  const detail::PatchRules rules(config);
  const detail::CellGroups groups = detail::group_by_tile(measurements, 1.0 / config.resolution_m);
  std::vector<detail::PatchTile*> tiles;
  for (const detail::TileKey key : groups.tile_keys) tiles.push_back(&map.grid_->tiles.get_or_create(key));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& range) {
    std::vector<Measurement> scratch;
    std::vector<std::pair<float, float>> heights;
    std::vector<Patch> cell_patches;
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      detail::for_each_cell_group(groups, t, scratch, [&](uint32_t local, std::span<const Measurement> cell) {
        heights.clear();
        for (const Measurement& m : cell) heights.emplace_back(m.z_m, m.variance_m2);
        detail::build_cell(heights, rules, cell_patches);
        tiles[t]->set(local, cell_patches);
      });
    }
  });
  return map;
}

void MlsMap::for_each_cell(const std::function<void(CellIndex, std::span<const Patch>)>& visit) const {
  for (const detail::TileKey key : grid_->tiles.sorted_keys()) {
    const detail::PatchTile& tile = *grid_->tiles.find(key);
    if (tile.used_cells() == 0) continue;
    for (uint32_t local = 0; local < detail::kTileCells; ++local) {
      const auto patches = tile.get(local);
      if (!patches.empty()) visit(detail::cell_from(key, local), patches);
    }
  }
}

std::size_t MlsMap::cell_count() const {
  std::size_t count = 0;
  for (const auto& [key, tile] : grid_->tiles) count += tile->used_cells();
  return count;
}

std::size_t MlsMap::patch_count() const {
  std::size_t count = 0;
  for_each_cell([&](CellIndex, std::span<const Patch> patches) { count += patches.size(); });
  return count;
}

std::size_t MlsMap::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + sizeof(detail::MlsGrid) + grid_->tiles.table_bytes();
  for (const auto& [key, tile] : grid_->tiles) bytes += tile->memory_bytes();
  return bytes;
}

std::optional<std::pair<CellIndex, CellIndex>> MlsMap::cell_bounds() const {
  std::optional<std::pair<CellIndex, CellIndex>> bounds;
  for_each_cell([&](CellIndex cell, std::span<const Patch>) { detail::widen_cell_bounds(bounds, cell); });
  return bounds;
}

bool operator==(const MlsMap& a, const MlsMap& b) {
  if (!(a.config_ == b.config_) || a.cell_count() != b.cell_count()) return false;
  bool equal = true;
  a.for_each_cell([&](CellIndex cell, std::span<const Patch> patches) {
    const auto other = b.patches(cell);
    equal = equal && other.size() == patches.size() &&
            std::memcmp(other.data(), patches.data(), patches.size_bytes()) == 0;
  });
  return equal;
}

}  // namespace octoray
