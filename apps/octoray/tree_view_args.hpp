// SPDX-License-Identifier: BSD-3-Clause
// What `octoray query`, `export` and `render` share: the map they read and the depth
// they look at it.
#pragma once

#include <octoray/io.hpp>

#include <CLI/CLI.hpp>

#include <filesystem>

namespace octoray::cli {

/// Adds `--depth D` (1..16, default 16: the finest voxels) to `command`.
inline void add_depth_option(CLI::App& command, int& depth) {
  command.add_option("--depth", depth, "Tree depth to look at: 16 the finest voxels, each level up doubles the edge")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
}

/// Reads an .ot or .bt map. A .bt stores no values: its leaves take the default clamping
/// bounds, as OctoMap reads them.
inline Octree read_map(const std::filesystem::path& path) { return read_tree(path, to_log_odds(MapConfig{})); }

}  // namespace octoray::cli
