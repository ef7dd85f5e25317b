// SPDX-License-Identifier: BSD-3-Clause
// The surface maps `octoray map` builds beside the octree from the same measurements of
// the same scans: the MLS map (--mls OUT.mls), its extended elevation view (--extended
// OUT.png) and the Kalman elevation map (--elevation OUT.png or OUT.npy). The map command
// needs three calls: add_mls_output_options, insert per scan, write at the end.
#pragma once

#include <octoray/elevation.hpp>
#include <octoray/mls.hpp>

#include <CLI/CLI.hpp>
#include <tbb/task_arena.h>

#include <filesystem>
#include <iosfwd>
#include <optional>

namespace octoray::cli {

struct MlsOutputOptions {
  std::filesystem::path path;           ///< empty: no .mls file
  std::filesystem::path extended_path;  ///< empty: no extended elevation picture
  double resolution_m = MlsConfig{}.resolution_m;
  double robot_height_m = MlsConfig{}.robot_height_m;
  std::filesystem::path elevation_path;  ///< .png or .npy; empty: no elevation map
  double elevation_resolution_m = MlsConfig{}.resolution_m;
  bool needs_mls() const { return !path.empty() || !extended_path.empty(); }
  bool any() const { return needs_mls() || !elevation_path.empty(); }
};

/// Adds --mls OUT.mls, --mls-resolution M, --robot-height M, --extended OUT.png,
/// --elevation OUT and --elevation-resolution M to `command`.
void add_mls_output_options(CLI::App& command, MlsOutputOptions& options);

class MlsOutput {
 public:
  /// Throws before any mapping work when a parameter is bad (the map command checks the
  /// output paths). `threads`: as --threads, the map's own task arena; 0: all cores.
  MlsOutput(const MlsOutputOptions& options, double max_range_m, int threads);
  void insert(const Scan& scan);
  /// Writes each map asked for and one summary line each to `out`; nothing when none was.
  void write(std::ostream& out);

 private:
  MlsOutputOptions options_;
  MlsConfig config_;  ///< the sensor model and range limit both maps' measurements share
  std::optional<MlsMap> map_;
  std::optional<ElevationMap> elevation_;
  tbb::task_arena arena_;
  double measure_s_ = 0.0, mls_s_ = 0.0, elevation_s_ = 0.0;
};

}  // namespace octoray::cli
