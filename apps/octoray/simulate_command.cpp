// SPDX-License-Identifier: BSD-3-Clause
// `octoray simulate`: a spinning LiDAR driven through an existing map, written as an
// OctoMap .graph (points in the sensor frame, node pose = sensor pose) that graph2tree reads.
#include "cli_checks.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "core/clock.hpp"

#include <octoray/io.hpp>
#include <octoray/simulate.hpp>

#include <chrono>
#include <iostream>
#include <sstream>

namespace octoray::cli {

namespace {

struct SimulateArgs {
  std::filesystem::path world;
  std::filesystem::path output;
  std::filesystem::path trajectory;
  LidarModel lidar;
  TrajectoryOptions path;
  std::vector<double> fov_deg;  // LO HI, when given
  std::string misses = "drop";
  uint64_t seed = 1;
};

const OptionNames kSimulateOptions{
    {"beams", "--beams"},          {"azimuths", "--azimuths"},   {"fov_min_deg", "--fov-deg LO HI"},
    {"fov_max_deg", "--fov-deg LO HI"}, {"max_range_m", "--max-range"}, {"range_noise_m", "--noise-m"},
    {"scans", "--scans"},          {"sensor_height_m", "--height-m"}};

std::string position_text(const Eigen::Vector3d& p) {
  std::ostringstream text;
  text << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return text.str();
}

/// The poses of --trajectory (read before the world, so a bad file costs no work), or the
/// automatic path when `poses` is empty.
std::vector<SensorPose> trajectory_for(const SimulateArgs& args, const LidarSimulator& simulator,
                                       std::vector<SensorPose> poses) {
  if (args.trajectory.empty()) return simulator.plan_trajectory(args.path);
  // A pose inside a wall or outside the mapped building would give a meaningless log.
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!simulator.is_free(poses[i].position_m, 0.0))
      throw IoError(args.trajectory.string() + ": pose " + std::to_string(i + 1) + " at " +
                    position_text(poses[i].position_m) + " m is not in the free space of " + args.world.string());
  return poses;
}

int run_simulate(SimulateArgs args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.fov_deg.size() == 2) {
    args.lidar.fov_min_deg = args.fov_deg[0];
    args.lidar.fov_max_deg = args.fov_deg[1];
  }
  args.lidar.misses = args.misses == "drop" ? MissPolicy::drop : MissPolicy::beyond_max_range;
  // Every parameter and path is checked before the world is read.
  validate_as_options(kSimulateOptions, [&] {
    validate(args.lidar);
    if (args.trajectory.empty()) validate(args.path);
  });
  std::vector<std::filesystem::path> inputs{args.world};
  if (!args.trajectory.empty()) inputs.push_back(args.trajectory);
  check_output(args.output, {".graph"}, inputs);

  std::vector<SensorPose> given;
  if (!args.trajectory.empty()) given = read_trajectory(args.trajectory);
  const Octree world = read_tree(args.world, to_log_odds(MapConfig{}));
  LidarSimulator simulator(world, args.lidar, args.seed);
  const std::vector<SensorPose> trajectory = trajectory_for(args, simulator, std::move(given));

  std::size_t points = 0, misses = 0, beams = 0, done = 0;
  ProgressBar progress;
  simulate_to_graph(simulator, trajectory, args.output, [&](const SimulatedScan& scan) {
    points += scan.points_sensor.size();
    misses += scan.misses;
    beams += scan.beams_cast;
    progress.update(static_cast<double>(++done) / trajectory.size(), points);
  });
  progress.finish();

  const double seconds = detail::seconds_since(start);
  std::cout << "wrote " << args.output.string() << ": " << trajectory.size() << " scans, " << points << " points ("
            << beams << " beams, " << misses << " without a hit within " << args.lidar.max_range_m << " m, "
            << (args.lidar.misses == MissPolicy::drop ? "dropped" : "placed just past max range") << ") in "
            << seconds << " s\n";
  std::cout << "trajectory: " << (args.trajectory.empty() ? "automatic" : args.trajectory.string()) << ", from "
            << position_text(trajectory.front().position_m) << " to " << position_text(trajectory.back().position_m)
            << " m\n";
  return kExitOk;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sim = app.add_subcommand("simulate", "Simulate a spinning LiDAR in an .bt/.ot world, write an OctoMap .graph");
  sim->add_option("--world", args->world, "World map (.bt or .ot) to cast beams against")->required();
  sim->add_option("-o,--output", args->output, "Output scan graph (.graph)")->required();
  auto* scans = sim->add_option("--scans", args->path.scans, "Scans along the automatic trajectory")
                    ->check(at_least(1))
                    ->capture_default_str();
  sim->add_option("--beams", args->lidar.beams, "Vertical channels")->check(at_least(1))->capture_default_str();
  sim->add_option("--azimuths", args->lidar.azimuths, "Beams per channel and turn")
      ->check(at_least(1))
      ->capture_default_str();
  sim->add_option("--fov-deg", args->fov_deg, "Vertical field of view LO HI in degrees (default -22.5 22.5)")
      ->expected(2)
      ->check(finite_number());
  sim->add_option("--max-range", args->lidar.max_range_m, "Range limit in metres")
      ->check(positive_number())
      ->capture_default_str();
  sim->add_option("--noise-m", args->lidar.range_noise_m, "Gaussian range noise (standard deviation) in metres")
      ->check(at_least(0))
      ->capture_default_str();
  sim->add_option("--misses", args->misses, "Beams without a hit: dropped, or a point just past max range")
      ->check(CLI::IsMember({"drop", "max-range"}))
      ->capture_default_str();
  sim->add_option("--seed", args->seed, "Seed of the noise")->capture_default_str();
  sim->add_option("--height-m", args->path.sensor_height_m, "Sensor height above the world's lowest face")
      ->check(finite_number())
      ->capture_default_str();
  sim->add_option("--trajectory", args->trajectory, "Poses 'x y z roll pitch yaw' a line, instead of the automatic path")
      ->excludes(scans);
  sim->callback([args, &exit_code] { exit_code = run_command([&] { return run_simulate(*args); }); });
}

}  // namespace octoray::cli
