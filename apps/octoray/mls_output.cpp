// SPDX-License-Identifier: BSD-3-Clause
#include "mls_output.hpp"

#include "cli_checks.hpp"
#include "output_text.hpp"

#include "core/clock.hpp"

#include <octoray/io.hpp>
#include <octoray/mls_io.hpp>

#include <array>
#include <ostream>

namespace octoray::cli {

void add_mls_output_options(CLI::App& command, MlsOutputOptions& options) {
  command.add_option("--mls", options.path, "Also build a multi-level surface map and write it here (.mls)");
  command.add_option("--mls-resolution", options.resolution_m, "MLS cell edge in metres")
      ->check(positive_number())
      ->capture_default_str();
  command.add_option("--robot-height", options.robot_height_m, "Robot height for the MLS map's gap cells, metres")
      ->check(positive_number())
      ->capture_default_str();
  command.add_option("--extended", options.extended_path,
                     "Also render the extended elevation map (the MLS map's cells as seen from above, vertical or "
                     "gap) here (.png)");
  command.add_option("--elevation", options.elevation_path,
                     "Also build the Kalman elevation map: its mean heights as a picture (.png), or mean and "
                     "variance as a numpy array of shape (nx, ny, 2) (.npy)");
  command.add_option("--elevation-resolution", options.elevation_resolution_m, "Elevation-map cell edge in metres")
      ->check(positive_number())
      ->capture_default_str();
}

MlsOutput::MlsOutput(const MlsOutputOptions& options, double max_range_m, int threads)
    : options_(options), arena_(threads > 0 ? threads : tbb::task_arena::automatic) {
  config_.resolution_m = options.resolution_m;
  config_.robot_height_m = options.robot_height_m;
  config_.max_range_m = max_range_m;
  if (!options.any()) return;
  validate_as_options({{"resolution_m", "--mls-resolution"}, {"robot_height_m", "--robot-height"},
                       {"max_range_m", "--max-range"}},
                      [&] { validate(config_); });
  if (options.needs_mls()) map_.emplace(config_);
  if (!options.elevation_path.empty()) elevation_.emplace(options.elevation_resolution_m);
}

void MlsOutput::insert(const Scan& scan) {
  if (!map_ && !elevation_) return;
  auto start = std::chrono::steady_clock::now();
  const std::vector<Measurement> measurements = to_measurements(scan, config_);
  measure_s_ += detail::seconds_since(start);
  if (map_) {
    start = std::chrono::steady_clock::now();
    arena_.execute([&] { map_->insert(measurements); });
    mls_s_ += detail::seconds_since(start);
  }
  if (elevation_) {
    start = std::chrono::steady_clock::now();
    arena_.execute([&] { elevation_->insert(measurements); });
    elevation_s_ += detail::seconds_since(start);
  }
}

void MlsOutput::write(std::ostream& out) {
  if (!options_.path.empty()) {
    write_mls(*map_, options_.path);
    out << "mls: " << options_.path.string() << ": " << map_->cell_count() << " cells, " << map_->patch_count()
        << " patches, " << map_->memory_bytes() / 1e6 << " MB, update " << mls_s_ + measure_s_ << " s\n";
  }
  if (!options_.extended_path.empty()) {
    write_mls_png(*map_, options_.extended_path, MlsLayer::extended);
    std::array<std::size_t, 4> counts{};  // by ExtendedClass
    map_->for_each_cell(
        [&](CellIndex c, std::span<const Patch>) { ++counts[std::size_t(extended_cell(*map_, c).cell_class)]; });
    out << "extended: " << options_.extended_path.string() << ": " << counts[1] << " cells seen from above, "
        << counts[2] << " vertical, " << counts[3] << " gap (robot height " << number_text(config_.robot_height_m)
        << " m), from the MLS map\n";
  }
  if (elevation_) {
    const ElevationMap& map = *elevation_;
    const bool npy = options_.elevation_path.extension() == ".npy";
    if (npy) write_elevation_npy(map, options_.elevation_path);
    else write_elevation_png(map, options_.elevation_path);
    out << "elevation: " << options_.elevation_path.string() << ": " << map.cell_count() << " cells of "
        << number_text(map.resolution_m()) << " m, ";
    if (npy) {
      const auto bounds = *map.cell_bounds();
      out << int64_t{bounds.second.x} - bounds.first.x + 1 << " x " << int64_t{bounds.second.y} - bounds.first.y + 1
          << " x 2 (mean, variance) from (" << number_text(bounds.first.x * map.resolution_m()) << ", "
          << number_text(bounds.first.y * map.resolution_m()) << ") m, ";
    }
    out << megabytes_text(map.memory_bytes()) << ", insert " << seconds_text(elevation_s_ + measure_s_) << "\n";
  }
}

}  // namespace octoray::cli
