// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/mls.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>

namespace octoray {

namespace detail {
struct ElevationGrid;
}

/// @brief Height estimate of an elevation-map cell.
struct ElevationCell {
  float mean_m = 0.0f;
  float variance_m2 = 0.0f;
};

/// @brief A classic elevation map: one Kalman-filtered height per cell of an unbounded
/// grid, fed the same measurements as an MlsMap (their variance grows with range).
class ElevationMap {
 public:
  explicit ElevationMap(double resolution_m = 0.1);
  ElevationMap(ElevationMap&&) noexcept;
  ElevationMap& operator=(ElevationMap&&) noexcept;
  ~ElevationMap();

  double resolution_m() const { return resolution_m_; }
  /// @brief Fuses each measurement into its cell, in order; `parallel` gives the same floats.
  void insert(std::span<const Measurement> measurements, MlsBackend backend = MlsBackend::parallel);
  std::optional<ElevationCell> cell(CellIndex cell) const;
  std::optional<ElevationCell> at(double x_m, double y_m) const;
  CellIndex cell_of(double x_m, double y_m) const;
  /// @brief Visits every cell holding a height, tiles of 32 x 32 cells by y then x and
  /// cells likewise inside a tile (as HeightMap and MlsMap).
  void for_each_cell(const std::function<void(CellIndex, const ElevationCell&)>& visit) const;
  std::size_t cell_count() const;
  /// @brief Bytes held by the grid (tiles and hash table).
  std::size_t memory_bytes() const;
  /// @brief Smallest and largest cell holding a height; nothing for an empty map.
  std::optional<std::pair<CellIndex, CellIndex>> cell_bounds() const;

 private:
  double resolution_m_;
  std::unique_ptr<detail::ElevationGrid> grid_;
};

/// @brief Renders the mean heights as an RGB PNG as write_height_png does: one pixel a
/// cell, north up, blue (low) to red (high) over the 1st to 99th percentile, unknown cells
/// black. Written through a temporary; throws IoError naming `path` for an empty or too
/// large map.
void write_elevation_png(const ElevationMap& map, const std::filesystem::path& path);

/// @brief Writes the map as a numpy .npy of float32, shape (nx, ny, 2) over cell_bounds():
/// [i, j, 0] is the mean height in metres and [i, j, 1] its variance in m^2 of cell
/// (first.x + i, first.y + j), whose centre is ((first.x + i + 0.5) * resolution,
/// (first.y + j + 0.5) * resolution); both NaN for an unknown cell. Through a temporary;
/// throws IoError naming `path` for an empty map.
void write_elevation_npy(const ElevationMap& map, const std::filesystem::path& path);

/// @brief Cell classes of an extended elevation map (Pfaff et al.).
enum class ExtendedClass : uint8_t { unknown, seen_from_above, vertical, gap };
std::string_view to_string(ExtendedClass extended_class);

/// @brief One extended-elevation cell: its class and the height a robot meets there (the
/// ground under the gap for a gap cell, else the top surface).
struct ExtendedCell {
  ExtendedClass cell_class = ExtendedClass::unknown;
  float height_m = 0.0f;
};

/// @brief The extended-elevation view of one MLS cell: gap when the free space above its
/// lowest patch is taller than the robot; vertical when its surfaces span more than
/// vertical_m without such a gap (a vertical patch or stacked patches); else seen from
/// above. The robot height is map.config().robot_height_m unless given.
ExtendedCell extended_cell(const MlsMap& map, CellIndex cell,
                           std::optional<double> robot_height_m = std::nullopt);

}  // namespace octoray
