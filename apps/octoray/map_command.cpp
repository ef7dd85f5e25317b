// SPDX-License-Identifier: BSD-3-Clause
// `octoray map`: streams scans from each input into a Mapper and writes .ot or .bt.
// Parameters and their checks are graph2tree's, so the same arguments give the same file.
// Long runs: --checkpoint-every and --resume (checkpoint.hpp), Ctrl-C (stop_signal.hpp).
#include "checkpoint.hpp"
#include "commands.hpp"
#include "mls_output.hpp"
#include "map_summary.hpp"
#include "progress.hpp"
#include "stop_signal.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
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
  int device_index = -1;
  std::vector<double> clamping;  // MIN MAX, when given
  std::vector<double> sensor;    // MISS HIT, when given
  std::vector<float> origin;     // X Y Z, when given
  std::filesystem::path pose_file;
  std::vector<double> origin_shift;  // X Y Z subtracted from every point and origin, when given
  std::uint64_t checkpoint_every = 0;  // scans; 0: no checkpoints
  bool resume = false;
  MlsOutputOptions mls;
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

/// Everything that decides the map, one "name value" a line: a checkpoint resumes only a
/// run whose text is the same. Inputs are named absolutely, with their sizes.
std::string map_parameters(const MapArgs& args) {
  std::ostringstream text;
  text.precision(17);
  const MapConfig& c = args.config;
  text << "resolution_m " << c.resolution_m << "\nmax_range_m " << c.max_range_m << "\nprob_hit " << c.prob_hit
       << "\nprob_miss " << c.prob_miss << "\nclamp_min " << c.clamp_min << "\nclamp_max " << c.clamp_max
       << "\noccupancy_threshold " << c.occupancy_threshold << "\n";
  if (args.origin.size() == 3) text << "origin " << args.origin[0] << " " << args.origin[1] << " " << args.origin[2] << "\n";
  if (!args.pose_file.empty()) text << "pose " << std::filesystem::absolute(args.pose_file).string() << "\n";
  if (args.origin_shift.size() == 3)
    text << "origin_shift " << args.origin_shift[0] << " " << args.origin_shift[1] << " " << args.origin_shift[2] << "\n";
  for (const auto& input : args.inputs) {
    std::error_code error;
    const auto bytes = std::filesystem::file_size(input, error);
    text << "input " << std::filesystem::absolute(input).string() << " " << (error ? 0 : bytes) << "\n";
  }
  return text.str();
}

/// Moves a scan into the shifted frame: each coordinate minus the shift, computed in double
/// and rounded once to float.
void shift_scan(Scan& scan, const Eigen::Vector3d& shift_m) {
  const auto shifted = [&](const Eigen::Vector3f& p) { return (p.cast<double>() - shift_m).cast<float>().eval(); };
  scan.origin_world = shifted(scan.origin_world);
  for (Eigen::Vector3f& p : scan.points_world) p = shifted(p);
}

/// One line a scan whose rays OctoMap would drop, as OctoMap drops them (it warns per point).
void warn_dropped_rays(const std::filesystem::path& input, std::size_t scan_index, std::uint64_t dropped,
                       std::uint64_t rays, double resolution_m) {
  std::cerr << "octoray: warning: " << input.string() << ": scan " << scan_index << ": " << dropped << " of " << rays
            << " rays dropped, their origin or end outside the key range (+-" << kTreeMaxVal * resolution_m
            << " m at this resolution; see --origin-shift)" << std::endl;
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
  if (!args.mls.path.empty() && (args.checkpoint_every > 0 || args.resume))
    throw std::invalid_argument("--mls cannot be combined with --checkpoint-every or --resume: checkpoints hold the "
                                "octree only");
  MlsOutput mls(args.mls, args.config.max_range_m);

  ScanSourceOptions source_options;
  if (args.origin.size() == 3) source_options.origin = Eigen::Vector3f(args.origin[0], args.origin[1], args.origin[2]);
  if (!args.pose_file.empty()) source_options.pose_file = args.pose_file;

  const Backend requested = *parse_backend(args.backend);  // CLI11 checked the name
  Mapper mapper(args.config, MapperOptions{requested, args.threads, args.device_index});
  if (requested == Backend::automatic) std::cout << explain_backend(requested) << "\n";

  std::optional<Checkpoints> checkpoints;
  if (args.checkpoint_every > 0 || args.resume) checkpoints.emplace(args.output, map_parameters(args));
  std::uint64_t scans_to_skip = 0;
  if (args.resume) {
    Resumed resumed = checkpoints->resume(args.config.resolution_m, to_log_odds(args.config));
    mapper.tree() = std::move(resumed.tree);
    scans_to_skip = resumed.scans_done;
    std::cout << "resuming after " << scans_to_skip << " scans from " << checkpoints->sidecar().string() << "\n";
  }
  const std::optional<Eigen::Vector3d> shift_m =
      args.origin_shift.size() == 3
          ? std::optional(Eigen::Vector3d(args.origin_shift[0], args.origin_shift[1], args.origin_shift[2]))
          : std::nullopt;

  MapTimes times;
  ProgressBar progress;
  const StopOnSignal stop;
  std::uint64_t scans_total = 0;  // over all inputs, as checkpoints count them
  for (std::size_t input = 0; input < args.inputs.size() && !stop.signal(); ++input) {
    auto read_start = std::chrono::steady_clock::now();
    const auto source = open_scan_source(args.inputs[input], source_options);
    const auto scans_in_input = source->size_hint();
    std::size_t scans_done = 0;
    while (!stop.signal()) {
      auto scan = source->next();
      if (!scan) break;
      times.read_s += seconds_since(read_start);
      ++scans_total;
      if (scans_total > scans_to_skip) {  // else the checkpoint holds it already
        if (shift_m) shift_scan(*scan, *shift_m);
        const InsertStats before = mapper.stats();
        mapper.insert(*scan);
        mls.insert(*scan);
        const std::uint64_t dropped = mapper.stats().dropped_rays - before.dropped_rays;
        if (dropped > 0) {
          progress.finish();
          warn_dropped_rays(args.inputs[input], scans_done, dropped, mapper.stats().rays - before.rays,
                            args.config.resolution_m);
        }
        if (args.checkpoint_every > 0 && scans_total % args.checkpoint_every == 0)
          checkpoints->write(mapper.tree(), scans_total);
      }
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
  // Stopped while skipping, the tree still holds the checkpoint's scans.
  const std::uint64_t scans_in_tree = std::max(scans_total, scans_to_skip);
  if (scans_total < scans_to_skip && !stop.signal())
    throw IoError(checkpoints->sidecar().string() + ": the checkpoint holds " + std::to_string(scans_to_skip) +
                  " scans but the inputs only " + std::to_string(scans_total));

  const auto write_start = std::chrono::steady_clock::now();
  write_tree(mapper.tree(), args.output);
  times.write_s = seconds_since(write_start);
  times.total_s = seconds_since(start);
  print_map_summary(std::cout, mapper, times, args.output);
  mls.write(std::cout);
  if (stop.signal()) {
    // The map so far is written; a checkpoint lets --resume finish the run.
    if (checkpoints) checkpoints->write(mapper.tree(), scans_in_tree);
    std::cerr << "octoray: stopped by signal " << stop.signal() << " after " << scans_in_tree << " scans; the map so far is in "
              << args.output.string() << (checkpoints ? " (continue with --resume)" : "") << std::endl;
    return 128 + stop.signal();
  }
  if (checkpoints) checkpoints->remove();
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
  add_device_option(*map, args->device_index);
  add_mls_output_options(*map, args->mls);
  map->add_option("--threads", args->threads, "Worker threads; 0: all cores")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  map->add_option("--clamping", args->clamping, "Clamping probabilities MIN MAX (default 0.1192 0.971)")
      ->expected(2);
  map->add_option("--sensor", args->sensor, "Sensor model probabilities MISS HIT (default 0.4 0.7)")->expected(2);
  map->add_option("--origin", args->origin, "Sensor origin X Y Z of .xyz/.ply scans (default 0 0 0)")->expected(3);
  map->add_option("--pose", args->pose_file, "4x4 pose file of .ply/.xyz scans");
  map->add_option("--origin-shift", args->origin_shift,
                  "Subtract X Y Z from every point and sensor origin (e.g. UTM data); the tree is in shifted coordinates")
      ->expected(3);
  map->add_option("--checkpoint-every", args->checkpoint_every,
                  "Write the map so far (OUTPUT.checkpoint-N.ot + OUTPUT.checkpoint) every N scans")
      ->check(CLI::PositiveNumber);
  map->add_flag("--resume", args->resume, "Continue a killed run from its last checkpoint (same arguments)");
  map->callback([args, &exit_code] { exit_code = run_command([&] { return run_map(*args); }); });
}

}  // namespace octoray::cli
