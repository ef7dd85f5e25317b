// SPDX-License-Identifier: BSD-3-Clause
#include "map_args.hpp"

#include "cli_checks.hpp"

#include <octoray/mapper.hpp>
#include <octoray/voxel_grid.hpp>

#include <sstream>
#include <stdexcept>

namespace octoray::cli {

namespace {

const OptionNames kMapOptions{{"resolution_m", "--resolution"},  {"max_range_m", "--max-range"},
                               {"clamp_min", "--clamping MIN MAX"}, {"clamp_max", "--clamping MIN MAX"},
                               {"prob_miss", "--sensor MISS HIT"},  {"prob_hit", "--sensor MISS HIT"},
                               {"threads", "--threads"},           {"device_index", "--device"}};

}  // namespace

MapConfig map_config(const MapArgs& args) {
  MapConfig config = args.config;
  if (const auto& clamping = args.clamping) {
    config.clamp_min = (*clamping)[0];
    config.clamp_max = (*clamping)[1];
  }
  if (const auto& sensor = args.sensor) {
    config.prob_miss = (*sensor)[0];
    config.prob_hit = (*sensor)[1];
  }
  validate_as_options(kMapOptions, [&] { validate(config); });
  return config;
}

std::string map_parameters(const MapArgs& args, const MapConfig& c) {
  std::ostringstream text;
  text.precision(17);
  text << "resolution_m " << c.resolution_m << "\nmax_range_m " << c.max_range_m << "\nprob_hit " << c.prob_hit
       << "\nprob_miss " << c.prob_miss << "\nclamp_min " << c.clamp_min << "\nclamp_max " << c.clamp_max
       << "\noccupancy_threshold " << c.occupancy_threshold << "\n";
  if (const auto& o = args.origin) text << "origin " << (*o)[0] << " " << (*o)[1] << " " << (*o)[2] << "\n";
  if (!args.pose_file.empty()) text << "pose " << std::filesystem::absolute(args.pose_file).string() << "\n";
  if (const auto& s = args.origin_shift) text << "origin_shift " << (*s)[0] << " " << (*s)[1] << " " << (*s)[2] << "\n";
  for (const auto& input : args.inputs) {
    std::error_code error;
    const auto bytes = std::filesystem::file_size(input, error);
    text << "input " << std::filesystem::absolute(input).string() << " " << (error ? 0 : bytes) << "\n";
  }
  return text.str();
}

ScanSourceOptions source_options(const MapArgs& args) {
  ScanSourceOptions options;
  if (const auto& o = args.origin) options.origin = Eigen::Vector3f((*o)[0], (*o)[1], (*o)[2]);
  if (!args.pose_file.empty()) options.pose_file = args.pose_file;
  return options;
}

MapConfig check_before_mapping(const MapArgs& args) {
  const MapConfig config = map_config(args);
  validate_as_options(kMapOptions, [&] { validate(MapperOptions{Backend::automatic, args.threads, args.device_index}); });
  if ((args.mls.any() || args.more.any()) && (args.checkpoint_every > 0 || args.resume))
    throw std::invalid_argument("--mls, --extended, --elevation, --points, --height and --grid cannot be combined with "
                                "--checkpoint-every or --resume: checkpoints hold the octree only");
  std::vector<std::filesystem::path> inputs = args.inputs;  // with the pose files they read
  if (!args.pose_file.empty()) inputs.push_back(args.pose_file);
  for (const auto& input : args.inputs)
    if (input.extension() == ".bin") inputs.push_back(input.parent_path() / "poses.txt");
  check_output(args.output, {".ot", ".bt"}, inputs);
  if (!args.mls.path.empty()) check_output(args.mls.path, {".mls"}, inputs);
  if (!args.mls.extended_path.empty()) check_output(args.mls.extended_path, {".png"}, inputs);
  if (!args.mls.elevation_path.empty()) check_output(args.mls.elevation_path, {".png", ".npy"}, inputs);
  if (!args.more.points_path.empty()) check_output(args.more.points_path, {".ply"}, inputs);
  if (!args.more.height_path.empty()) check_output(args.more.height_path, {".png"}, inputs);
  if (!args.more.grid_path.empty()) check_output(args.more.grid_path, {".npy", ".vdb"}, inputs);
  if (args.more.grid_path.extension() == ".vdb")
    if (const std::string problem = VoxelGrid::vdb_unavailable(); !problem.empty())
      throw std::invalid_argument("--grid " + args.more.grid_path.string() + ": " + problem);
  const ScanSourceOptions options = source_options(args);
  for (const auto& input : args.inputs) open_scan_source(input, options);
  return config;
}

}  // namespace octoray::cli
