// SPDX-License-Identifier: BSD-3-Clause
// `octoray map`: streams scans from each input into a Mapper and writes .ot or .bt.
// Parameters and their checks are graph2tree's, so the same arguments give the same file.
#include "commands.hpp"
#include "map_summary.hpp"
#include "progress.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

namespace octoray::cli {

namespace {

struct MapArgs {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;
  MapConfig config;  // OctoMap's defaults, as graph2tree's
  std::string backend = "auto";
  int threads = 0;
  std::vector<double> clamping;  // MIN MAX, when given
  std::vector<double> sensor;    // MISS HIT, when given
  std::vector<float> origin;     // X Y Z, when given
  std::filesystem::path pose_file;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// graph2tree's checks, so no argument it rejects is accepted here.
void check_parameters(const MapArgs& args) {
  if (!(args.config.resolution_m > 0.0)) throw std::invalid_argument("--resolution must be positive");
  const MapConfig& c = args.config;
  if (!(c.clamp_min < c.clamp_max && c.clamp_min >= 0.0 && c.clamp_max <= 1.0))
    throw std::invalid_argument("--clamping MIN MAX needs 0 <= MIN < MAX <= 1 (got " + std::to_string(c.clamp_min) +
                                " " + std::to_string(c.clamp_max) + ")");
  if (!(c.prob_miss < c.prob_hit && c.prob_miss >= 0.0 && c.prob_hit <= 1.0))
    throw std::invalid_argument("--sensor MISS HIT needs 0 <= MISS < HIT <= 1 (got " + std::to_string(c.prob_miss) +
                                " " + std::to_string(c.prob_hit) + ")");
}

/// Fails before any mapping work when the output could not be written at the end.
void check_output(const std::filesystem::path& output) {
  const std::string extension = output.extension().string();
  if (extension != ".ot" && extension != ".bt")
    throw IoError(output.string() + ": unknown octree extension '" + extension + "' (use .ot or .bt)");
  const std::filesystem::path folder = output.parent_path().empty() ? "." : output.parent_path();
  if (::access(folder.c_str(), W_OK) != 0)
    throw IoError(output.string() + ": cannot write: folder '" + folder.string() + "': " + std::strerror(errno));
}

void say_backend(const Mapper& mapper, Backend requested) {
  if (requested != Backend::automatic) return;
  std::cout << "backend auto: " << to_string(mapper.backend())
            << (mapper.backend() == Backend::vulkan ? " (Vulkan device found)" : " (no Vulkan device)") << "\n";
}

int run_map(MapArgs args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.clamping.size() == 2) {
    args.config.clamp_min = args.clamping[0];
    args.config.clamp_max = args.clamping[1];
  }
  if (args.sensor.size() == 2) {
    args.config.prob_miss = args.sensor[0];
    args.config.prob_hit = args.sensor[1];
  }
  check_parameters(args);
  check_output(args.output);

  ScanSourceOptions source_options;
  if (args.origin.size() == 3) source_options.origin = Eigen::Vector3f(args.origin[0], args.origin[1], args.origin[2]);
  if (!args.pose_file.empty()) source_options.pose_file = args.pose_file;

  const Backend requested = *parse_backend(args.backend);  // CLI11 checked the name
  Mapper mapper(args.config, MapperOptions{requested, args.threads});
  say_backend(mapper, requested);

  MapTimes times;
  ProgressBar progress;
  for (std::size_t input = 0; input < args.inputs.size(); ++input) {
    auto read_start = std::chrono::steady_clock::now();
    const auto source = open_scan_source(args.inputs[input], source_options);
    const auto scans_in_input = source->size_hint();
    std::size_t scans_done = 0;
    while (auto scan = source->next()) {
      times.read_s += seconds_since(read_start);
      mapper.insert(*scan);
      ++scans_done;
      // Each input counts alike; within one, scans count alike when their number is known.
      const double within = scans_in_input && *scans_in_input > 0
                                ? static_cast<double>(scans_done) / static_cast<double>(*scans_in_input)
                                : 0.0;
      progress.update((static_cast<double>(input) + std::min(within, 1.0)) / args.inputs.size(),
                      mapper.stats().points);
      read_start = std::chrono::steady_clock::now();
    }
    times.read_s += seconds_since(read_start);
  }
  progress.finish();

  const auto write_start = std::chrono::steady_clock::now();
  write_tree(mapper.tree(), args.output);
  times.write_s = seconds_since(write_start);
  times.total_s = seconds_since(start);
  print_map_summary(std::cout, mapper, times, args.output);
  return kExitOk;
}

}  // namespace

void add_map_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* map = app.add_subcommand("map", "Map scans into an occupancy octree (.ot or .bt), as graph2tree would");
  map->add_option("inputs", args->inputs, "Scan files: .graph, KITTI .bin, .ply, .xyz")->required();
  map->add_option("-o,--output", args->output, "Output tree, .ot (full) or .bt (max-likelihood)")->required();
  map->add_option("--resolution", args->config.resolution_m, "Voxel edge in metres")->capture_default_str();
  map->add_option("--max-range", args->config.max_range_m, "Cut rays at this range in metres; negative: unlimited")
      ->capture_default_str();
  map->add_option("--backend", args->backend, "Where rays are traversed")
      ->check(CLI::IsMember({"auto", "serial", "tbb", "vulkan"}))
      ->capture_default_str();
  map->add_option("--threads", args->threads, "Worker threads; 0: all cores")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  map->add_option("--clamping", args->clamping, "Clamping probabilities MIN MAX (default 0.1192 0.971)")
      ->expected(2);
  map->add_option("--sensor", args->sensor, "Sensor model probabilities MISS HIT (default 0.4 0.7)")->expected(2);
  map->add_option("--origin", args->origin, "Sensor origin X Y Z of .xyz/.ply scans (default 0 0 0)")->expected(3);
  map->add_option("--pose", args->pose_file, "4x4 pose file of a .ply scan");
  map->callback([args, &exit_code] { exit_code = run_command([&] { return run_map(*args); }); });
}

}  // namespace octoray::cli
