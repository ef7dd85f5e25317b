// SPDX-License-Identifier: BSD-3-Clause
#include "more_outputs.hpp"

#include "cli_checks.hpp"
#include "output_text.hpp"

#include "core/clock.hpp"

#include <octoray/io.hpp>

#include <ostream>
#include <sstream>

namespace octoray::cli {

namespace {

KeyBox given_bounds(const std::array<double, 6>& b, double resolution_m) {
  std::ostringstream where;
  where << "--grid-bounds " << b[0] << " " << b[1] << " " << b[2] << " " << b[3] << " " << b[4] << " " << b[5];
  KeyBox box;
  for (int axis = 0; axis < 3; ++axis) {
    if (b[axis] > b[axis + 3]) throw std::invalid_argument(where.str() + ": min above max on " + "xyz"[axis]);
    const auto low = coord_to_key(b[axis], 1.0 / resolution_m), high = coord_to_key(b[axis + 3], 1.0 / resolution_m);
    if (!low || !high)
      throw std::invalid_argument(where.str() + ": outside the key range (+-" +
                                  number_text(resolution_m * kTreeMaxVal) + " m at this resolution)");
    (axis == 0 ? box.min.x : axis == 1 ? box.min.y : box.min.z) = *low;
    (axis == 0 ? box.max.x : axis == 1 ? box.max.y : box.max.z) = *high;
  }
  return box;
}

}  // namespace

void add_more_output_options(CLI::App& command, MoreOutputOptions& options) {
  command.add_option("--points", options.points_path, "Also write the point cloud map (the scans' points) here (.ply)");
  command.add_option("--points-voxel", options.points_voxel_m,
                     "Thin the point cloud to the first point of each voxel of this edge, metres; 0: every point")
      ->check(at_least(0.0))
      ->capture_default_str();
  command.add_option("--height", options.height_path, "Also build the 2.5D height map (mean height a cell), PNG here");
  command.add_option("--height-resolution", options.height_resolution_m, "Height-map cell edge in metres")
      ->check(positive_number())
      ->capture_default_str();
  command.add_option("--grid", options.grid_path,
                     "Also build the dense voxel grid of log-odds, here (.npy, or .vdb when built with OpenVDB)");
  command.add_option("--grid-bounds", options.grid_bounds_m,
                     "Grid box X0 Y0 Z0 X1 Y1 Z1 in metres (default: what the scans' rays reach)")
      ->check(finite_number());
}

MoreOutputs::MoreOutputs(const MoreOutputOptions& options, const MapConfig& config,
                         const std::optional<KeyBox>& scan_bounds)
    : options_(options) {
  if (!options.points_path.empty()) points_.emplace(options.points_voxel_m, config.max_range_m);
  if (!options.height_path.empty()) height_.emplace(options.height_resolution_m, config.max_range_m);
  if (options.grid_path.empty()) return;
  if (!options.grid_bounds_m && !scan_bounds)
    throw std::invalid_argument("--grid: no point of the scans is inside the key range: nothing to bound the grid");
  const KeyBox box = options.grid_bounds_m ? given_bounds(*options.grid_bounds_m, config.resolution_m) : *scan_bounds;
  try {
    grid_.emplace(config.resolution_m, to_log_odds(config), box);
  } catch (const std::length_error& error) {
    throw std::invalid_argument(std::string("--grid: ") + error.what());
  }
}

void MoreOutputs::attach_to(Mapper& mapper) {
  if (grid_) mapper.attach(*grid_);
}

void MoreOutputs::insert(const Scan& scan) {
  auto timed = [&](double& seconds, auto&& work) {
    const auto start = std::chrono::steady_clock::now();
    work();
    seconds += detail::seconds_since(start);
  };
  if (points_) timed(points_s_, [&] { points_->insert(scan); });
  if (height_) timed(height_s_, [&] { height_->insert(scan); });
}

void MoreOutputs::write(std::ostream& out) {
  if (points_) {
    points_->write_ply(options_.points_path);
    out << "points: " << options_.points_path.string() << ": " << points_->point_count() << " points, "
        << megabytes_text(points_->memory_bytes()) << " in memory (+" << megabytes_text(points_->spool_bytes())
        << " spooled to disk), insert " << seconds_text(points_s_) << "\n";
  }
  if (height_) {
    write_height_png(*height_, options_.height_path);
    out << "height: " << options_.height_path.string() << ": " << height_->cell_count() << " cells of "
        << number_text(height_->resolution_m()) << " m, " << megabytes_text(height_->memory_bytes()) << ", insert "
        << seconds_text(height_s_) << "\n";
  }
  if (grid_) {
    const VoxelGrid& grid = *grid_;
    if (options_.grid_path.extension() == ".vdb") grid.write_vdb(options_.grid_path);
    else grid.write_npy(options_.grid_path);
    const double r = grid.resolution_m();
    const auto corner = [&](int axis) { return (int(grid.box().min[axis]) - kTreeMaxVal) * r; };
    out << "grid: " << options_.grid_path.string() << ": " << grid.shape()[0] << " x " << grid.shape()[1] << " x "
        << grid.shape()[2] << " voxels of " << number_text(r) << " m from (" << number_text(corner(0)) << ", "
        << number_text(corner(1)) << ", " << number_text(corner(2)) << ") m, " << megabytes_text(grid.memory_bytes())
        << ", updated in the octree's merge\n";
  }
}

}  // namespace octoray::cli
