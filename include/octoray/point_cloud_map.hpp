// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/scan.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace octoray {

/// @brief The simplest map: the scans' points accumulated in the world frame, streamed to
/// a scratch file as they come (memory does not grow with the points), and written once as
/// binary PLY. Optionally thinned by a voxel filter that keeps the first point to land in
/// each voxel (memory then grows with the voxels kept, not with the points).
class PointCloudMap {
 public:
  /// `voxel_m`: edge of the thinning filter's voxels (cell floor(p * (1 / voxel_m)) per
  /// axis); 0: keep every point. `max_range_m`: points farther from the scan's origin
  /// (|p - o| in float) are left out, as they give no occupied voxel in the octree;
  /// negative: unlimited. Non-finite points are left out. Throws std::invalid_argument for
  /// a negative or non-finite voxel edge or a non-finite max range; IoError when no
  /// scratch file can be made.
  explicit PointCloudMap(double voxel_m = 0.0, double max_range_m = -1.0);
  PointCloudMap(PointCloudMap&&) noexcept;
  PointCloudMap& operator=(PointCloudMap&&) noexcept;
  ~PointCloudMap();

  void insert(const Scan& scan);
  /// @brief Writes the points kept so far, in insertion order, as binary little-endian PLY
  /// (float x y z) through a temporary renamed into place; throws IoError naming `path`.
  void write_ply(const std::filesystem::path& path) const;

  std::size_t point_count() const { return point_count_; }
  /// @brief Bytes in memory: the filter's voxel set (0 without a filter).
  std::size_t memory_bytes() const;
  /// @brief Bytes of points in the scratch file (an unnamed temporary file, gone at exit).
  std::size_t spool_bytes() const { return point_count_ * 3 * sizeof(float); }

 private:
  struct VoxelSet;
  double voxel_m_;
  double max_range_m_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> spool_;
  std::unique_ptr<VoxelSet> voxels_;
  std::size_t point_count_ = 0;
};

}  // namespace octoray
