// SPDX-License-Identifier: BSD-3-Clause
// The options of `octoray map`, shared with `octoray-mpi` (apps/octoray-mpi), which takes
// the same arguments, and the --origin-shift both apply to every scan.
#include "cli_checks.hpp"
#include "commands.hpp"
#include "map_args.hpp"

#include <octoray/backend.hpp>

namespace octoray::cli {

namespace {

/// "auto = ...; serial = ...; ...": the backends of the table, for --help.
std::string backend_help_text() {
  std::string text = "Where rays are traversed: auto = " + std::string(backend_help(Backend::automatic));
  for (Backend backend : all_backends())
    text += "; " + std::string(to_string(backend)) + " = " + std::string(backend_help(backend));
  return text;
}

}  // namespace

std::vector<std::string> backend_choices() {
  std::vector<std::string> names{"auto"};
  for (Backend backend : all_backends()) names.emplace_back(to_string(backend));
  return names;
}

void add_map_options(CLI::App& map, MapArgs& args) {
  map.add_option("inputs", args.inputs, "Scan files: .graph, KITTI .bin, .ply, .xyz")->required();
  map.add_option("-o,--output", args.output, "Output tree, .ot (full) or .bt (max-likelihood)")->required();
  map.add_option("--resolution", args.config.resolution_m, "Voxel edge in metres")
      ->check(positive_number())
      ->capture_default_str();
  map.add_option("--max-range", args.config.max_range_m, "Cut rays at this range in metres; negative: unlimited")
      ->check(finite_number())
      ->capture_default_str();
  map.add_option("--backend", args.backend, backend_help_text())
      ->check(CLI::IsMember(backend_choices()))
      ->capture_default_str();
  add_device_option(map, args.device_index);
  add_mls_output_options(map, args.mls);
  map.add_option("--threads", args.threads, "Worker threads; 0: all cores")->check(at_least(0))->capture_default_str();
  map.add_option("--clamping", args.clamping, "Clamping probabilities MIN MAX (default 0.1192 0.971)")
      ->check(finite_number());
  map.add_option("--sensor", args.sensor, "Sensor model probabilities MISS HIT (default 0.4 0.7)")
      ->check(finite_number());
  map.add_option("--origin", args.origin, "Sensor origin X Y Z of .xyz/.ply scans (default 0 0 0)")
      ->check(finite_number());
  map.add_option("--pose", args.pose_file, "4x4 pose file of .ply/.xyz scans (finite numbers)");
  map.add_option("--origin-shift", args.origin_shift,
                 "Subtract X Y Z from every point and sensor origin (e.g. UTM data); the tree is in shifted "
                 "coordinates")
      ->check(finite_number());
}

void shift_scan(Scan& scan, const std::array<double, 3>& shift) {
  const Eigen::Vector3d shift_m(shift[0], shift[1], shift[2]);
  const auto shifted = [&](const Eigen::Vector3f& p) { return (p.cast<double>() - shift_m).cast<float>().eval(); };
  scan.origin_world = shifted(scan.origin_world);
  for (Eigen::Vector3f& p : scan.points_world) p = shifted(p);
}

}  // namespace octoray::cli
