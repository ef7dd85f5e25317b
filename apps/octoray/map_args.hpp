// SPDX-License-Identifier: BSD-3-Clause
// The arguments of `octoray map` and what is derived from them before any scan is read:
// the checked map parameters, the parameter text a checkpoint must match, the readers'
// options, and every check that can fail before the first scan.
#pragma once

#include "mls_output.hpp"
#include "more_outputs.hpp"

#include <octoray/config.hpp>
#include <octoray/io.hpp>
#include <octoray/scan.hpp>

#include <CLI/CLI.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace octoray::cli {

struct MapArgs {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;
  MapConfig config;  // OctoMap's defaults, as graph2tree's
  std::string backend = "auto";
  int threads = 0;
  int device_index = -1;
  std::optional<std::array<double, 2>> clamping;  // MIN MAX
  std::optional<std::array<double, 2>> sensor;    // MISS HIT
  std::optional<std::array<float, 3>> origin;     // X Y Z
  std::filesystem::path pose_file;
  std::optional<std::array<double, 3>> origin_shift;  // X Y Z subtracted from every point and origin
  std::uint64_t checkpoint_every = 0;  // scans; 0: no checkpoints
  bool resume = false;
  MlsOutputOptions mls;
  MoreOutputOptions more;  // --points, --height, --grid
};

/// The map parameters with --clamping and --sensor applied, checked by the library's rules
/// (graph2tree's, so no argument it rejects is accepted here).
MapConfig map_config(const MapArgs& args);

/// Everything that decides the map, one "name value" a line: a checkpoint resumes only a
/// run whose text is the same. Inputs are named absolutely, with their sizes.
std::string map_parameters(const MapArgs& args, const MapConfig& config);

ScanSourceOptions source_options(const MapArgs& args);

/// Everything that can fail before the first scan is mapped, so a bad argument or file
/// costs no work: the parameters, the outputs, and every input opened (a .graph's node
/// count checked against its size, a .bin's line of poses.txt, a PLY header, the pose
/// file). Returns map_config(args).
MapConfig check_before_mapping(const MapArgs& args);

/// Adds the options every command that maps takes (all of `octoray map`'s but
/// --checkpoint-every and --resume) to `command`, filling `args`.
void add_map_options(CLI::App& command, MapArgs& args);

/// --origin-shift: each coordinate of the scan minus the shift, computed in double and
/// rounded once to float.
void shift_scan(Scan& scan, const std::array<double, 3>& shift);

}  // namespace octoray::cli
