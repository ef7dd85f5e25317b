// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/mls.hpp>
#include <octoray/scan.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

namespace octoray {

namespace detail {
struct HeightGrid;
}

/// @brief One height-map cell: the mean height of its points and how many there were.
struct HeightCell {
  double mean_m = 0.0;
  uint32_t point_count = 0;
};

/// @brief A 2.5D height map: the mean height of the points that fell into each cell of an
/// unbounded grid (cell floor(x * (1 / resolution)), likewise y). No probabilities, no
/// variances, no free space and one height a cell: the simplest 2.5D map, beside the
/// Kalman-filtered ElevationMap. Sums are kept in double, so the mean does not depend on
/// how many points a cell holds beyond rounding.
class HeightMap {
 public:
  /// `max_range_m`: points farther from the scan's origin are ignored (|p - o| in float,
  /// as the MLS map measures range); negative: unlimited. Throws std::invalid_argument for
  /// a resolution that is not positive and finite, or a max range that is not finite.
  explicit HeightMap(double resolution_m = 0.1, double max_range_m = -1.0);
  HeightMap(HeightMap&&) noexcept;
  HeightMap& operator=(HeightMap&&) noexcept;
  ~HeightMap();

  double resolution_m() const { return resolution_m_; }
  /// @brief Adds the scan's finite points within max range to their cells, in order.
  void insert(const Scan& scan);
  std::optional<HeightCell> cell(CellIndex cell) const;
  std::optional<HeightCell> at(double x_m, double y_m) const;
  CellIndex cell_of(double x_m, double y_m) const;
  /// @brief Visits every cell holding a point, tiles by y then x and cells likewise.
  void for_each_cell(const std::function<void(CellIndex, const HeightCell&)>& visit) const;
  std::size_t cell_count() const;
  /// @brief Bytes held by the grid (tiles and hash table).
  std::size_t memory_bytes() const;
  /// @brief Smallest and largest cell holding a point; nothing for an empty map.
  std::optional<std::pair<CellIndex, CellIndex>> cell_bounds() const;

 private:
  double resolution_m_;
  double max_range_m_;
  std::unique_ptr<detail::HeightGrid> grid_;
};

/// @brief Renders the mean heights as an RGB PNG, one pixel a cell, north up, blue (low)
/// to red (high) over the 1st to 99th percentile; cells without points black. Written
/// through a temporary; throws IoError naming `path` for an empty or too large map.
void write_height_png(const HeightMap& map, const std::filesystem::path& path);

}  // namespace octoray
