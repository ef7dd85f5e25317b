// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/config.hpp>
#include <octoray/scan.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace octoray {

class Octree;

namespace detail {
struct MlsGrid;
}

/// @brief One surface patch of a cell: the height of its top, that height's variance and
/// how far the occupied interval reaches below the top (0 for a horizontal patch).
struct Patch {
  float mean_m = 0.0f;
  float variance_m2 = 0.0f;
  float depth_m = 0.0f;
  float bottom_m() const { return mean_m - depth_m; }
  bool vertical() const { return depth_m > 0.0f; }
  friend bool operator==(const Patch&, const Patch&) = default;
};

/// @brief Range noise of the sensor: sigma(r) = sigma_at_zero_m + sigma_per_range2 * r^2.
/// The defaults (2 cm at the sensor, 6.5 cm at 30 m) are a spinning LiDAR's height error.
struct SensorModel {
  double sigma_at_zero_m = 0.02;
  double sigma_per_range2 = 5e-5;  ///< 1/m
  /// @brief Variance of a height measured at `range_m`.
  float variance_m2(float range_m) const;
  friend bool operator==(const SensorModel&, const SensorModel&) = default;
};

/// @brief MLS parameters (Triebel, Pfaff, Burgard 2006), with the paper's values.
struct MlsConfig {
  double resolution_m = 0.1;  ///< cell edge
  /// Heights further apart than this are separate surfaces (a robot-height-scale gap).
  double gap_m = 1.0;
  /// An interval taller than this is a vertical patch.
  double vertical_m = 0.10;
  /// A measurement within this many sigma of a patch updates it (Kalman).
  double gate_sigmas = 3.0;
  /// Measurements farther than this from the sensor are ignored; negative: unlimited.
  double max_range_m = -1.0;
  /// Robot height for gap cells of the extended elevation map and for fit queries.
  double robot_height_m = 1.0;
  SensorModel sensor;
  friend bool operator==(const MlsConfig&, const MlsConfig&) = default;
};

/// @brief Checks resolution_m, gap_m, gate_sigmas, robot_height_m > 0; vertical_m and the
/// sensor model's sigmas >= 0; max_range_m finite (negative: unlimited); all finite.
/// @throws InvalidConfig naming the field (as "gap_m").
void validate(const MlsConfig& config);

/// @brief One height measurement: a point in the world frame and its height variance.
struct Measurement {
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;
  float variance_m2 = 0.0f;
};

/// @brief Integer address of a grid cell: floor(coordinate / resolution).
struct CellIndex {
  int32_t x = 0, y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

/// @brief How insert() runs: `serial` is the specification (one measurement after the
/// other, in scan order); `parallel` groups a scan's measurements by cell, keeping their
/// order, and updates cells in parallel with TBB. Both give bitwise-equal maps.
enum class MlsBackend { serial, parallel };

/// @brief A multi-level surface map: an unbounded 2D grid whose cells hold height-sorted
/// patches. Cells live in hashed tiles created as scans reach them, so memory grows with
/// the mapped area, not with the number of points.
///
/// Update rule of a measurement z (sigma_z^2) in its cell: take the patch whose mean is
/// closest to z; if |z - mean| <= gate_sigmas * sqrt(var + sigma_z^2) (and z is not
/// inside that patch's vertical interval: a vertical patch's mean is its top), Kalman-update it;
/// else if z lies inside a patch's occupied interval [mean - depth, mean], drop z; else
/// insert (z, sigma_z^2, 0). Merge rule (depth growth): afterwards, two neighbouring
/// patches whose occupied intervals are at most gap_m apart become one spanning both; it
/// is vertical (mean and variance of the higher top, depth = span) when the span exceeds
/// vertical_m, else the Kalman fusion of the two. So patches of a cell are always more
/// than gap_m apart, as in batch creation.
class MlsMap {
 public:
  explicit MlsMap(const MlsConfig& config = {});
  MlsMap(const MlsMap&);
  MlsMap& operator=(const MlsMap&);
  MlsMap(MlsMap&&) noexcept;
  MlsMap& operator=(MlsMap&&) noexcept;
  ~MlsMap();

  const MlsConfig& config() const { return config_; }
  double resolution_m() const { return config_.resolution_m; }

  /// @brief Turns a scan into measurements with the sensor model (range from the origin;
  /// non-finite and out-of-range points are skipped) and inserts them.
  void insert(const Scan& scan, MlsBackend backend = MlsBackend::parallel);
  /// @brief Applies the update rule to each measurement, in order.
  void insert(std::span<const Measurement> measurements, MlsBackend backend = MlsBackend::parallel);
  /// @brief Batch creation from a cloud: per cell, heights sorted and split at gaps
  /// larger than gap_m; an interval taller than vertical_m becomes a vertical patch (its
  /// highest point's height and variance, depth = its length), any other the Kalman
  /// fusion of its points (lowest first).
  static MlsMap from_cloud(std::span<const Measurement> measurements, const MlsConfig& config = {});

  CellIndex cell_of(double x_m, double y_m) const;
  /// @brief Centre of a cell in metres.
  std::pair<double, double> cell_centre(CellIndex cell) const;
  /// @brief Patches of a cell, lowest first; empty for an unknown cell. Valid until the
  /// map is next modified.
  std::span<const Patch> patches(CellIndex cell) const;
  std::span<const Patch> patches_at(double x_m, double y_m) const { return patches(cell_of(x_m, y_m)); }
  /// @brief Replaces a cell's patches (which must be sorted and apart); used by readers.
  void set_patches(CellIndex cell, std::span<const Patch> patches);

  /// @brief Visits every non-empty cell in a fixed order: tiles of 32 x 32 cells by y then
  /// x, and cells likewise inside a tile.
  void for_each_cell(const std::function<void(CellIndex, std::span<const Patch>)>& visit) const;
  std::size_t cell_count() const;   ///< non-empty cells
  std::size_t patch_count() const;
  /// @brief Bytes held by the grid (tiles, patch pools, hash table).
  std::size_t memory_bytes() const;
  /// @brief Smallest and largest non-empty cell index; nothing for an empty map.
  std::optional<std::pair<CellIndex, CellIndex>> cell_bounds() const;

  /// @brief Same config and, cell by cell, bitwise-equal patches.
  friend bool operator==(const MlsMap& a, const MlsMap& b);

 private:
  MlsConfig config_;
  std::unique_ptr<detail::MlsGrid> grid_;
};

/// @brief Measurements of a scan under `config`'s sensor model and range limit.
std::vector<Measurement> to_measurements(const Scan& scan, const MlsConfig& config);

/// @brief An MLS map from an occupancy octree: each column of occupied voxels becomes
/// patches by the batch rule, a voxel being a height at its centre with variance
/// resolution^2 / 12. The map's resolution is the tree's; `config` gives the rest.
/// @throws std::length_error when the occupied voxels (pruned leaves expanded) would not
/// fit in this machine's memory as measurements.
MlsMap mls_from_octree(const Octree& tree, MlsConfig config = {});

/// @brief The highest patch whose top is at or below z_m, if any.
std::optional<Patch> surface_under(const MlsMap& map, double x_m, double y_m, double z_m);
/// @brief Whether a robot of height `height_m` standing at z_m fits: a surface is under
/// it and no patch's occupied interval reaches into (z_m, z_m + height_m].
bool robot_fits(const MlsMap& map, double x_m, double y_m, double z_m, double height_m);

}  // namespace octoray
