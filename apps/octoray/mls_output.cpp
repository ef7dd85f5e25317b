// SPDX-License-Identifier: BSD-3-Clause
#include "mls_output.hpp"

#include "cli_checks.hpp"

#include "core/clock.hpp"

#include <octoray/io.hpp>
#include <octoray/mls_io.hpp>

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
}

MlsOutput::MlsOutput(const MlsOutputOptions& options, double max_range_m, int threads)
    : path_(options.path), arena_(threads > 0 ? threads : tbb::task_arena::automatic) {
  if (path_.empty()) return;
  MlsConfig config;
  config.resolution_m = options.resolution_m;
  config.robot_height_m = options.robot_height_m;
  config.max_range_m = max_range_m;
  validate_as_options({{"resolution_m", "--mls-resolution"}, {"robot_height_m", "--robot-height"},
                       {"max_range_m", "--max-range"}},
                      [&] { validate(config); });
  map_.emplace(config);
}

void MlsOutput::insert(const Scan& scan) {
  if (!map_) return;
  const auto start = std::chrono::steady_clock::now();
  arena_.execute([&] { map_->insert(scan); });
  insert_s_ += detail::seconds_since(start);
}

void MlsOutput::write(std::ostream& out) {
  if (!map_) return;
  write_mls(*map_, path_);
  out << "mls: " << path_.string() << ": " << map_->cell_count() << " cells, " << map_->patch_count()
      << " patches, " << map_->memory_bytes() / 1e6 << " MB, update " << insert_s_ << " s\n";
}

}  // namespace octoray::cli
