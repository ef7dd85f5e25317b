// SPDX-License-Identifier: BSD-3-Clause
// The other map representations `octoray map` builds beside the octree in the same pass
// over the scans: --points (point cloud map, PLY), --height (2.5D height map, PNG) and
// --grid (dense voxel grid, .npy or OpenVDB's .vdb). As MlsOutput: options, checks before mapping, insert
// per scan, write at the end.
#pragma once

#include <octoray/height_map.hpp>
#include <octoray/mapper.hpp>
#include <octoray/point_cloud_map.hpp>
#include <octoray/voxel_grid.hpp>

#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>

namespace octoray::cli {

struct MoreOutputOptions {
  std::filesystem::path points_path;  ///< empty: none
  double points_voxel_m = 0.0;
  std::filesystem::path height_path;
  double height_resolution_m = 0.1;
  std::filesystem::path grid_path;
  std::optional<std::array<double, 6>> grid_bounds_m;  ///< X0 Y0 Z0 X1 Y1 Z1; none: the scans'
  bool any() const { return !points_path.empty() || !height_path.empty() || !grid_path.empty(); }
  /// The grid takes its bounds from a first pass over the scans.
  bool grid_needs_scan_bounds() const { return !grid_path.empty() && !grid_bounds_m; }
};

/// Adds --points, --points-voxel, --height, --height-resolution, --grid and --grid-bounds.
void add_more_output_options(CLI::App& command, MoreOutputOptions& options);

class MoreOutputs {
 public:
  /// Throws before any mapping work for a bad parameter, bad bounds or a grid too large for
  /// memory. `scan_bounds`: the scans' key box when grid_needs_scan_bounds().
  MoreOutputs(const MoreOutputOptions& options, const MapConfig& config, const std::optional<KeyBox>& scan_bounds);
  /// The grid takes the mapper's own updates as they merge (no second ray traversal).
  void attach_to(Mapper& mapper);
  void insert(const Scan& scan);
  /// Writes each representation asked for and one summary line each to `out`.
  void write(std::ostream& out);

 private:
  MoreOutputOptions options_;
  std::optional<PointCloudMap> points_;
  std::optional<HeightMap> height_;
  std::optional<VoxelGrid> grid_;
  double points_s_ = 0.0, height_s_ = 0.0;
};

}  // namespace octoray::cli
