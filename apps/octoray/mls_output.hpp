// SPDX-License-Identifier: BSD-3-Clause
// The MLS map that `octoray map --mls OUT.mls` builds beside the octree, from the same
// scans. The map command needs three calls: add_mls_output_options, insert per scan,
// write at the end.
#pragma once

#include <octoray/mls.hpp>

#include <CLI/CLI.hpp>
#include <tbb/task_arena.h>

#include <filesystem>
#include <iosfwd>
#include <optional>

namespace octoray::cli {

struct MlsOutputOptions {
  std::filesystem::path path;  ///< empty: no MLS map
  double resolution_m = MlsConfig{}.resolution_m;
  double robot_height_m = MlsConfig{}.robot_height_m;
};

/// Adds --mls OUT.mls, --mls-resolution M and --robot-height M to `command`.
void add_mls_output_options(CLI::App& command, MlsOutputOptions& options);

class MlsOutput {
 public:
  /// Throws before any mapping work when a parameter is bad (the map command checks the
  /// output path). `threads`: as --threads, the map's own task arena; 0: all cores.
  MlsOutput(const MlsOutputOptions& options, double max_range_m, int threads);
  void insert(const Scan& scan);
  /// Writes the map and one summary line to `out`; nothing when --mls was not given.
  void write(std::ostream& out);

 private:
  std::filesystem::path path_;
  std::optional<MlsMap> map_;
  tbb::task_arena arena_;
  double insert_s_ = 0.0;
};

}  // namespace octoray::cli
