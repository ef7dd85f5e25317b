// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/mls.hpp>

#include <memory>
#include <optional>
#include <string_view>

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
  std::size_t cell_count() const;
  std::size_t memory_bytes() const;

 private:
  double resolution_m_;
  std::unique_ptr<detail::ElevationGrid> grid_;
};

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
