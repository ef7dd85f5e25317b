// SPDX-License-Identifier: BSD-3-Clause
// `octoray localize`: 6D Monte Carlo localization of a .graph's scans in an .bt/.ot map.
// The .graph's node poses are the odometry (only their changes move the particles) and,
// for a simulated log, the ground truth the errors are measured against.
#include "cli_checks.hpp"
#include "commands.hpp"
#include "localize_report.hpp"

#include "core/clock.hpp"
#include "io/atomic_file.hpp"

#include <octoray/backend.hpp>
#include <octoray/io.hpp>
#include <octoray/localization.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <numbers>

namespace octoray::cli {

namespace {

struct LocalizeArgs {
  std::filesystem::path map;
  std::filesystem::path scans;
  std::filesystem::path output;
  std::filesystem::path truth_output;  // the .graph's own poses, when asked for
  std::vector<double> initial;         // X Y Z ROLL PITCH YAW (m, deg)
  std::vector<double> initial_offset;  // DX DY DZ DROLL DPITCH DYAW (m, deg)
  std::vector<double> initial_sigma;   // SX SY SZ SROLL SPITCH SYAW (m, deg)
  std::vector<double> odometry_noise;  // M DEG [FRACTION_T FRACTION_R]
  std::vector<double> perturb_odometry;  // M DEG
  LocalizationOptions filter;
  DivergenceRule divergence;
  int skip_scans = 10;
  std::string backend = "tbb";
};

const OptionNames kLocalizeOptions{
    {"particles", "--particles"},
    {"beams", "--beams"},
    {"threads", "--threads"},
    {"device_index", "--device"},
    {"beam.max_range_m", "--max-range"},
    {"beam.hit_sigma_m", "--hit-sigma"},
    {"likelihood_exponent", "--likelihood-exponent"},
    {"odometry.translation_m", "--odometry-noise"},
    {"odometry.rotation_rad", "--odometry-noise"},
    {"odometry.translation_fraction", "--odometry-noise"},
    {"odometry.rotation_fraction", "--odometry-noise"},
    {"position_sigma_m.x", "--initial-sigma"},
    {"position_sigma_m.y", "--initial-sigma"},
    {"position_sigma_m.z", "--initial-sigma"},
    {"rotation_sigma_rad.roll", "--initial-sigma"},
    {"rotation_sigma_rad.pitch", "--initial-sigma"},
    {"rotation_sigma_rad.yaw", "--initial-sigma"}};

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

Eigen::Isometry3d pose_of(const std::vector<double>& xyz_rpy_deg) {
  return pose_from_xyz_rpy({xyz_rpy_deg[0], xyz_rpy_deg[1], xyz_rpy_deg[2]},
                           {radians(xyz_rpy_deg[3]), radians(xyz_rpy_deg[4]), radians(xyz_rpy_deg[5])});
}

/// --initial, or the first scan's own pose; --initial-offset moves it in the world frame
/// and turns it in the sensor frame.
Eigen::Isometry3d initial_pose(const LocalizeArgs& args, const Eigen::Isometry3d& first_true_pose) {
  Eigen::Isometry3d start = args.initial.empty() ? first_true_pose : pose_of(args.initial);
  if (args.initial_offset.empty()) return start;
  const std::vector<double>& d = args.initial_offset;
  start.translation() += Eigen::Vector3d(d[0], d[1], d[2]);
  const Eigen::Vector3d turn_rad(radians(d[3]), radians(d[4]), radians(d[5]));
  start.linear() = start.linear() * pose_from_xyz_rpy(Eigen::Vector3d::Zero(), turn_rad).linear();
  return start;
}

void check_map(const Octree& map, const std::filesystem::path& path) {
  bool occupied = false;
  const double threshold = map.params().occupied;
  map.for_each_leaf([&](const Leaf& leaf) { occupied = occupied || leaf.log_odds >= threshold; });
  if (!map.root()) throw IoError(path.string() + ": the map is empty (no nodes): nothing to localize in");
  if (!occupied) throw IoError(path.string() + ": the map has no occupied voxel: nothing to localize against");
}

int run_localize(LocalizeArgs args) {
  const auto start = std::chrono::steady_clock::now();
  InitialSpread spread;
  if (!args.initial_sigma.empty()) {
    const std::vector<double>& s = args.initial_sigma;
    spread.position_sigma_m = {s[0], s[1], s[2]};
    spread.rotation_sigma_rad = {radians(s[3]), radians(s[4]), radians(s[5])};
  }
  if (!args.odometry_noise.empty()) {
    const std::vector<double>& n = args.odometry_noise;
    if (n.size() == 3) throw std::invalid_argument("--odometry-noise: give M DEG or M DEG FRACTION_T FRACTION_R");
    args.filter.odometry.translation_m = n[0];
    args.filter.odometry.rotation_rad = radians(n[1]);
    if (n.size() == 4) args.filter.odometry.translation_fraction = n[2], args.filter.odometry.rotation_fraction = n[3];
  }
  args.filter.backend = *parse_backend(args.backend);  // CLI11 checked the name
  validate_as_options(kLocalizeOptions, [&] {
    validate(args.filter);
    validate(spread);
  });
  check_output(args.output, {".txt", ".tum"}, {args.map, args.scans});
  if (!args.truth_output.empty()) {
    check_output(args.truth_output, {".txt", ".tum"}, {args.map, args.scans});
    if (std::filesystem::absolute(args.truth_output) == std::filesystem::absolute(args.output))
      throw std::invalid_argument("--truth-output: is also -o: give two files");
  }

  std::vector<LocalizationScan> scans = read_localization_scans(args.scans);
  if (scans.empty()) throw IoError(args.scans.string() + ": holds no scans: nothing to localize");
  const Octree map = read_tree(args.map, to_log_odds(MapConfig{}));
  check_map(map, args.map);

  std::vector<Eigen::Isometry3d> truth;
  for (const LocalizationScan& scan : scans) truth.push_back(scan.T_world_sensor_odometry);
  if (!args.perturb_odometry.empty()) {
    const std::vector<Eigen::Isometry3d> odometry =
        perturb_odometry(truth, args.perturb_odometry[0], radians(args.perturb_odometry[1]), args.filter.seed);
    for (std::size_t i = 0; i < scans.size(); ++i) scans[i].T_world_sensor_odometry = odometry[i];
  }

  if (args.filter.backend == Backend::automatic) std::cout << explain_backend(Backend::automatic) << "\n";
  ParticleFilter filter(map, args.filter);
  filter.initialize(initial_pose(args, truth.front()), spread);
  std::vector<LocalizationStep> steps;
  std::vector<Eigen::Isometry3d> estimate;
  const auto filter_start = std::chrono::steady_clock::now();
  for (const LocalizationScan& scan : scans) {
    steps.push_back(filter.update(scan));
    estimate.push_back(steps.back().T_world_sensor);
  }
  const double filter_seconds = detail::seconds_since(filter_start);
  detail::write_atomically(args.output, [&](std::ostream& out) { write_tum_trajectory(out, estimate); });
  if (!args.truth_output.empty())
    detail::write_atomically(args.truth_output, [&](std::ostream& out) { write_tum_trajectory(out, truth); });

  std::size_t rays = 0;
  for (const LocalizationStep& step : steps) rays += static_cast<std::size_t>(step.beams_used) * args.filter.particles;
  std::cout << "wrote " << args.output.string() << ": " << scans.size() << " poses; " << args.filter.particles
            << " particles x up to " << args.filter.beams << " beams, " << rays << " ray casts in " << filter_seconds
            << " s (" << 1000.0 * filter_seconds / static_cast<double>(scans.size()) << " ms a scan, "
            << static_cast<double>(rays) / std::max(filter_seconds, 1e-9) << " rays/s); " << detail::seconds_since(start)
            << " s in all\n";
  const DivergenceVerdict verdict = judge_divergence(steps, args.divergence);
  print_divergence(std::cout, verdict, args.divergence);
  const int skip = std::min<int>(args.skip_scans, static_cast<int>(scans.size()) - 1);
  print_errors(std::cout, trajectory_errors(estimate, truth, skip), scans.size());
  return verdict.diverged ? kExitDiverged : kExitOk;
}

}  // namespace

void add_localize_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand("localize", "Localize a .graph's scans in an .bt/.ot map (6D particle filter), "
                                                 "write the trajectory in the TUM format");
  cmd->add_option("MAP", args->map, "Map to localize in (.bt or .ot)")->required();
  cmd->add_option("SCANS", args->scans, "Scans (.graph); its node poses are the odometry and the ground truth")
      ->required();
  cmd->add_option("-o,--output", args->output, "Trajectory (.txt or .tum): 't tx ty tz qx qy qz qw' a line")->required();
  cmd->add_option("--truth-output", args->truth_output, "Also write the .graph's own poses (.txt or .tum), as -o");
  auto* initial = cmd->add_option("--initial", args->initial, "Initial pose X Y Z ROLL PITCH YAW (m, deg); "
                                                              "default: the first scan's own pose")
                      ->expected(6)
                      ->check(finite_number());
  cmd->add_option("--initial-offset", args->initial_offset,
                  "Start this far from the initial pose: DX DY DZ (m, world frame) DROLL DPITCH DYAW (deg)")
      ->expected(6)
      ->check(finite_number())
      ->excludes(initial);
  cmd->add_option("--initial-sigma", args->initial_sigma,
                  "Spread of the initial cloud SX SY SZ (m) SROLL SPITCH SYAW (deg); default 0.3 0.3 0.05 1.15 1.15 8.6")
      ->expected(6)
      ->check(at_least(0));
  cmd->add_option("--particles", args->filter.particles, "Particles")->check(at_least(1))->capture_default_str();
  cmd->add_option("--beams", args->filter.beams, "Beams of each scan the filter weighs")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_option("--odometry-noise", args->odometry_noise,
                  "Motion noise per scan M DEG [FRACTION_T FRACTION_R]: sigma of each axis = M (DEG) + FRACTION x "
                  "the step; default 0.02 0.57 0.1 0.1")
      ->expected(2, 4)
      ->check(at_least(0));
  cmd->add_option("--perturb-odometry", args->perturb_odometry,
                  "Add Gaussian noise M DEG to each odometry step before the filter sees it (studies, tests)")
      ->expected(2)
      ->check(at_least(0));
  cmd->add_option("--max-range", args->filter.beam.max_range_m, "Range limit of the casts and the beam model (m)")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--hit-sigma", args->filter.beam.hit_sigma_m, "Beam model: sigma of a hit's range (m)")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--likelihood-exponent", args->filter.likelihood_exponent,
                  "Scale of a scan's log-likelihood in (0, 1]: beams are not independent")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--min-inliers", args->divergence.min_inlier_fraction,
                  "Diverged when the best particle explains fewer beams than this fraction...")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--lost-scans", args->divergence.lost_scans, "...for this many scans in a row")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_option("--skip", args->skip_scans, "Scans left out of the error RMS while the filter converges")
      ->check(at_least(0))
      ->capture_default_str();
  cmd->add_option("--seed", args->filter.seed, "Seed of the filter's random streams")->capture_default_str();
  cmd->add_option("--threads", args->filter.threads, "Ray-casting threads (0: all cores); the result is the same")
      ->check(at_least(0))
      ->capture_default_str();
  cmd->add_option("--backend", args->backend,
                  "Where the rays are cast (serial, tbb, vulkan, or auto as `octoray devices` says); the result is "
                  "the same")
      ->check(CLI::IsMember(backend_choices()))
      ->capture_default_str();
  add_device_option(*cmd, args->filter.device_index);
  cmd->callback([args, &exit_code] { exit_code = run_command([&] { return run_localize(*args); }); });
}

}  // namespace octoray::cli
