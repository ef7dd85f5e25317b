// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/config.hpp>
#include <octoray/key.hpp>
#include <octoray/leaf_range.hpp>
#include <octoray/mapper.hpp>
#include <octoray/scan.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <span>
#include <vector>

namespace octoray {

/// @brief A dense, bounded 3D grid of log-odds over a box of finest-level keys: one float
/// a voxel, NaN for unknown, constant-time access. Memory is 4 bytes a voxel of the box,
/// seen or not: the price of a full grid.
class VoxelGrid {
 public:
  /// @brief Throws std::invalid_argument for a box whose min exceeds its max on an axis,
  /// and std::length_error (saying how many bytes, and the limit) when the grid needs more
  /// than `max_bytes`.
  VoxelGrid(double resolution_m, const LogOddsParams& params, const KeyBox& box,
            std::size_t max_bytes = default_max_bytes());
  /// @brief Half of this machine's physical memory: a grid beyond it would not fit beside
  /// the rest of the program.
  static std::size_t default_max_bytes();
  /// @brief Bytes the values of a grid over `box` take.
  static std::size_t bytes_for(const KeyBox& box);

  double resolution_m() const { return resolution_m_; }
  const LogOddsParams& params() const { return params_; }
  const KeyBox& box() const { return box_; }
  /// @brief Voxels along x, y and z.
  std::array<std::size_t, 3> shape() const { return shape_; }
  bool contains(const Key& key) const;
  /// @brief The voxel's log-odds; nothing when unknown or outside the box.
  std::optional<float> log_odds(const Key& key) const;
  /// @brief All values, x slowest and z fastest: index (x * ny + y) * nz + z from the box's
  /// min corner (numpy's C order for shape (nx, ny, nz)).
  std::span<const float> values() const { return values_; }
  std::size_t memory_bytes() const { return values_.size() * sizeof(float); }

  /// @brief Applies one update to a voxel inside the box as OctoMap's updateNode does to a
  /// leaf: early exit at the clamp bound, add, clamp; an unknown voxel starts at 0.
  void update(const Key& key, bool occupied);

  /// @brief Writes values() as a numpy .npy (version 1.0, little-endian float32, shape
  /// (nx, ny, nz), NaN unknown) through a temporary; throws IoError naming `path`.
  void write_npy(const std::filesystem::path& path) const;
  /// @brief Why this process cannot write .vdb, or empty when it can: OpenVDB was found when
  /// octoray was configured and its writer module (liboctoray_vdb.so, loaded on first use;
  /// the environment variable OCTORAY_VDB_MODULE names another) loads.
  static std::string vdb_unavailable();
  /// @brief Writes the grid as an OpenVDB FloatGrid named "log_odds": each known voxel an
  /// active voxel holding its log-odds, unknown voxels inactive at the background 0 (the
  /// log-odds of probability 0.5). A voxel's index coordinate is its key minus 32768 on
  /// each axis (floor(coordinate / resolution)), and the grid's linear transform (voxel
  /// size resolution_m, translated by half a voxel) maps it to the voxel's centre, the
  /// octree's key_to_coord. Through a temporary; throws IoError naming `path`, also when
  /// vdb_unavailable() is not empty.
  void write_vdb(const std::filesystem::path& path) const;

 private:
  std::size_t index(const Key& key) const;
  double resolution_m_;
  LogOddsParams params_;
  KeyBox box_;
  std::array<std::size_t, 3> shape_{};
  std::vector<float> values_;
};

/// @brief Builds a VoxelGrid from scans with the octree's own stages 1-2 (the same ray
/// traversal and per-scan deduplication on the chosen backend) and its update rule, so
/// every voxel equals the octree's finest-level value at its key (that of the leaf, or of
/// the pruned node, holding it) for the same scans and config.
class VoxelGridMapper {
 public:
  /// @brief Throws as Mapper for a bad config or backend, InvalidConfig ("bbx") when a
  /// bounding-box limit is set (the grid's box bounds the map instead), and as VoxelGrid.
  VoxelGridMapper(const MapConfig& config, const KeyBox& box, const MapperOptions& options = {},
                  std::size_t max_bytes = VoxelGrid::default_max_bytes());
  ~VoxelGridMapper();
  VoxelGridMapper(const VoxelGridMapper&) = delete;
  VoxelGridMapper& operator=(const VoxelGridMapper&) = delete;

  void insert(const Scan& scan);
  const VoxelGrid& grid() const { return grid_; }

 private:
  struct Impl;
  MapConfig config_;
  VoxelGrid grid_;
  std::unique_ptr<Impl> impl_;
};

/// @brief The key box of the voxels the rays of `scans` can reach: each finite origin and
/// end point, a point beyond `max_range_m` (when >= 0) taken at that range along its ray,
/// grown by one voxel on each side for the rounding of the cut; nothing when no point is
/// inside the key range.
class KeyBoxBuilder {
 public:
  KeyBoxBuilder(double resolution_m, double max_range_m)
      : inverse_resolution_(1.0 / resolution_m), max_range_m_(max_range_m) {}
  void add(const Scan& scan);
  std::optional<KeyBox> box() const;

 private:
  void add(const Eigen::Vector3f& point);
  double inverse_resolution_;
  double max_range_m_;
  std::optional<KeyBox> box_;
};

}  // namespace octoray
