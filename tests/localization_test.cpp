// SPDX-License-Identifier: BSD-3-Clause
// The 6D particle filter on simulated logs: in Debian's geb079.bt (a building floor) and in
// a staircase made here, it converges from a start 0.5 m and 10 degrees off, keeps track
// from the true start, reports divergence in the wrong map, and gives the same poses for a
// seed on one thread or two.
#include <octoray/io.hpp>
#include <octoray/localization.hpp>
#include <octoray/simulate.hpp>

#include "localization/beam_model.hpp"
#include "localization/resampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

namespace octoray {
namespace {

constexpr const char* kGeb079 = "/usr/share/doc/liboctomap-dev/examples/data/geb079.bt";
constexpr double kDegree = std::numbers::pi / 180.0;
constexpr int kSkipScans = 10;  // left out of the RMS: the filter is still converging

/// A corridor 2 m wide with a flight of 8 steps (0.3 m run, 0.17 m rise) between a lower
/// floor (x < 0) and a landing (x > 2.4), closed by end walls and a ceiling at 3.5 m.
Octree staircase() {
  Octree world(0.1, to_log_odds(MapConfig{}));
  const auto occupy = [&](double x, double y, double z) { world.update_node(Eigen::Vector3d(x, y, z), true); };
  const auto floor_height = [](double x) { return x < 0.0 ? 0.0 : 0.17 * std::min(8, 1 + static_cast<int>(x / 0.3)); };
  for (double x = -2.05; x <= 4.45; x += 0.1) {
    for (double y = -0.95; y <= 0.95; y += 0.1) {
      occupy(x, y, floor_height(x) - 0.05);
      occupy(x, y, 3.45);
    }
    for (double z = 0.05; z <= 3.45; z += 0.1) occupy(x, -1.05, z), occupy(x, 1.05, z);
  }
  for (int step = 1; step <= 8; ++step)  // risers
    for (double y = -0.95; y <= 0.95; y += 0.1)
      for (double z = 0.05; z < 0.17 * step; z += 0.1) occupy(0.3 * (step - 1) + 0.05, y, z);
  for (double y = -0.95; y <= 0.95; y += 0.1)
    for (double z = 0.05; z <= 3.45; z += 0.1) occupy(-2.05, y, z), occupy(4.45, y, z);
  return world;
}

LidarModel test_lidar() {
  LidarModel model;
  model.beams = 16;
  model.azimuths = 90;
  model.fov_min_deg = -45.0;
  model.fov_max_deg = 30.0;
  model.max_range_m = 10.0;
  model.range_noise_m = 0.02;
  return model;
}

/// Climbing the stairs 1.0 m above the treads, turning slowly left and right.
std::vector<SensorPose> stair_climb() {
  std::vector<SensorPose> poses;
  for (int i = 0; i < 36; ++i) {
    SensorPose pose;
    const double x = -1.6 + 0.15 * i;
    const double tread = x < 0.0 ? 0.0 : 0.17 * std::min(8, 1 + static_cast<int>(x / 0.3));
    pose.position_m = {x, 0.1 * std::sin(0.3 * i), tread + 1.0};
    pose.yaw_rad = 0.3 * std::sin(0.2 * i);
    poses.push_back(pose);
  }
  return poses;
}

struct Log {
  std::vector<LocalizationScan> scans;  // odometry perturbed
  std::vector<Eigen::Isometry3d> truth;
};

Log simulate_log(const Octree& world, const std::vector<SensorPose>& poses, double odometry_sigma_m,
                 double odometry_sigma_rad) {
  LidarSimulator simulator(world, test_lidar(), 11);
  Log log;
  for (const SensorPose& pose : poses) {
    log.truth.push_back(pose_from_xyz_rpy(pose.position_m, {pose.roll_rad, pose.pitch_rad, pose.yaw_rad}));
    log.scans.push_back(LocalizationScan{Eigen::Isometry3d::Identity(), simulator.scan(pose).points_sensor});
  }
  const std::vector<Eigen::Isometry3d> odometry = perturb_odometry(log.truth, odometry_sigma_m, odometry_sigma_rad, 5);
  for (std::size_t i = 0; i < odometry.size(); ++i) log.scans[i].T_world_sensor_odometry = odometry[i];
  return log;
}

LocalizationOptions test_options(int threads = 0) {
  LocalizationOptions options;
  options.particles = 200;
  options.beams = 50;
  options.beam.max_range_m = test_lidar().max_range_m;
  options.seed = 3;
  options.threads = threads;
  return options;
}

/// The first true pose moved 0.5 m (0.3, 0.4, 0 in the world) and turned 10 degrees in yaw.
Eigen::Isometry3d off_start(const Eigen::Isometry3d& truth) {
  Eigen::Isometry3d start = truth;
  start.translation() += Eigen::Vector3d(0.3, 0.4, 0.0);
  start.linear() = start.linear() * pose_from_xyz_rpy(Eigen::Vector3d::Zero(), {0.0, 0.0, 10.0 * kDegree}).linear();
  return start;
}

struct FilterRun {
  std::vector<LocalizationStep> steps;
  std::vector<Eigen::Isometry3d> estimate;
};

FilterRun localize(const Octree& map, const Log& log, const Eigen::Isometry3d& start, const LocalizationOptions& options,
             std::size_t scans = 0) {
  ParticleFilter filter(map, options);
  filter.initialize(start, InitialSpread{});
  FilterRun run;
  const std::size_t count = scans == 0 ? log.scans.size() : scans;
  for (std::size_t i = 0; i < count; ++i) {
    run.steps.push_back(filter.update(log.scans[i]));
    run.estimate.push_back(run.steps.back().T_world_sensor);
  }
  return run;
}

void expect_converged(const FilterRun& run, const Log& log) {
  const TrajectoryErrors errors = trajectory_errors(run.estimate, log.truth, kSkipScans);
  EXPECT_LT(errors.position_rms_m, 0.10);
  EXPECT_LT(errors.yaw_rms_rad, 2.0 * kDegree);
  EXPECT_FALSE(judge_divergence(run.steps, DivergenceRule{}).diverged);
}

Octree geb079() { return read_tree(kGeb079, to_log_odds(MapConfig{})); }

std::vector<SensorPose> geb079_path(const Octree& world) {
  LidarSimulator planner(world, test_lidar(), 1);
  TrajectoryOptions path;
  path.scans = 30;
  path.sensor_height_m = 1.0;
  return planner.plan_trajectory(path);
}

TEST(Localization, Geb079ConvergesFromAnOffStart) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  const Octree world = geb079();
  const Log log = simulate_log(world, geb079_path(world), 0.03, 1.0 * kDegree);
  const FilterRun run = localize(world, log, off_start(log.truth.front()), test_options());
  expect_converged(run, log);
  // The start really was off: the first estimate is far from the truth.
  EXPECT_GT((run.estimate.front().translation() - log.truth.front().translation()).norm(), 0.15);
}

TEST(Localization, Geb079NeverLosesTrackFromTheTrueStart) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  const Octree world = geb079();
  const Log log = simulate_log(world, geb079_path(world), 0.03, 1.0 * kDegree);
  const FilterRun run = localize(world, log, log.truth.front(), test_options());
  const TrajectoryErrors errors = trajectory_errors(run.estimate, log.truth, 0);
  for (std::size_t i = 0; i < errors.position_error_m.size(); ++i) {
    EXPECT_LT(errors.position_error_m[i], 0.25) << "scan " << i;
    EXPECT_LT(errors.yaw_error_rad[i], 5.0 * kDegree) << "scan " << i;
    EXPECT_GE(run.steps[i].best_inlier_fraction, 0.7) << "scan " << i;
  }
}

TEST(Localization, StaircaseConvergesFromAnOffStart) {
  const Octree world = staircase();
  const Log log = simulate_log(world, stair_climb(), 0.02, 1.0 * kDegree);
  const FilterRun run = localize(world, log, off_start(log.truth.front()), test_options());
  expect_converged(run, log);
  // The height follows the stairs: 1.36 m of climb, tracked to within the position error.
  EXPECT_NEAR(run.estimate.back().translation().z(), log.truth.back().translation().z(), 0.1);
}

TEST(Localization, WrongMapIsReportedAsDivergence) {
  if (!std::filesystem::exists(kGeb079)) GTEST_SKIP() << kGeb079 << " is not installed (liboctomap-dev)";
  // geb079's office scans, localized in the staircase from the staircase's own start.
  const Octree building = geb079();
  const Log offices = simulate_log(building, geb079_path(building), 0.03, 1.0 * kDegree);
  const Octree stairs = staircase();
  const FilterRun wrong = localize(stairs, offices, simulate_log(stairs, stair_climb(), 0.0, 0.0).truth.front(),
                             test_options(), 12);
  const DivergenceVerdict verdict = judge_divergence(wrong.steps, DivergenceRule{});
  EXPECT_TRUE(verdict.diverged);
  EXPECT_LT(verdict.lowest_fraction, 0.5);
}

TEST(Localization, SameSeedSamePosesOnOneOrTwoThreads) {
  const Octree world = staircase();
  const Log log = simulate_log(world, stair_climb(), 0.02, 1.0 * kDegree);
  const Eigen::Isometry3d start = off_start(log.truth.front());
  const FilterRun one = localize(world, log, start, test_options(1), 8);
  const FilterRun two = localize(world, log, start, test_options(2), 8);
  LocalizationOptions other_seed = test_options(2);
  other_seed.seed = 4;
  const FilterRun other = localize(world, log, start, other_seed, 8);
  bool differs_with_seed = false;
  for (std::size_t i = 0; i < one.estimate.size(); ++i) {
    EXPECT_EQ(std::memcmp(one.estimate[i].matrix().data(), two.estimate[i].matrix().data(), sizeof(double) * 16), 0)
        << "scan " << i;
    differs_with_seed = differs_with_seed || !one.estimate[i].isApprox(other.estimate[i], 1e-12);
  }
  EXPECT_TRUE(differs_with_seed);
}

TEST(Localization, AScanWithoutPointsOnlyMovesTheParticles) {
  const Octree world = staircase();
  LocalizationOptions options = test_options();
  options.odometry = OdometryNoise{0.0, 0.0, 0.0, 0.0};  // exact steps: the cloud moves rigidly
  ParticleFilter filter(world, options);
  const Eigen::Isometry3d start = pose_from_xyz_rpy({-1.0, 0.0, 1.0}, {0.0, 0.0, 0.0});
  filter.initialize(start, InitialSpread{});
  const std::vector<Eigen::Isometry3d> before = filter.poses();
  const std::vector<double> weights = filter.weights();
  filter.update(LocalizationScan{start, {}});
  const Eigen::Isometry3d moved = pose_from_xyz_rpy({-0.5, 0.0, 1.0}, {0.0, 0.0, 0.0});
  const LocalizationStep step = filter.update(LocalizationScan{moved, {Eigen::Vector3f::Zero()}});
  EXPECT_EQ(step.beams_used, 0);  // a point at the origin is no beam
  EXPECT_FALSE(step.resampled);
  EXPECT_EQ(filter.weights(), weights);
  for (std::size_t i = 0; i < before.size(); ++i)
    EXPECT_TRUE(filter.poses()[i].isApprox(before[i] * pose_from_xyz_rpy({0.5, 0.0, 0.0}, {0.0, 0.0, 0.0}), 1e-9));
}

TEST(Localization, RefusesBadOptions) {
  const Octree world = staircase();
  LocalizationOptions options = test_options();
  options.particles = 0;
  EXPECT_THROW(ParticleFilter(world, options), InvalidConfig);
  options = test_options();
  options.beam.hit_sigma_m = std::nan("");
  EXPECT_THROW(ParticleFilter(world, options), InvalidConfig);
  options = test_options();
  options.device_index = -2;
  EXPECT_THROW(ParticleFilter(world, options), InvalidConfig);
  ParticleFilter filter(world, test_options());
  InitialSpread spread;
  spread.position_sigma_m.x() = -1.0;
  EXPECT_THROW(filter.initialize(Eigen::Isometry3d::Identity(), spread), InvalidConfig);
}

TEST(Localization, LowVarianceResamplingKeepsEachParticleAboutNwTimes) {
  const std::vector<double> weights{0.5, 0.25, 0.25, 0.0};
  for (double u0 : {1e-9, 0.5, 1.0}) {
    const std::vector<std::size_t> picked = detail::low_variance_indices(weights, u0);
    std::vector<int> copies(weights.size(), 0);
    for (std::size_t i : picked) ++copies[i];
    EXPECT_EQ(copies, (std::vector<int>{2, 1, 1, 0})) << "u0 " << u0;
  }
  EXPECT_DOUBLE_EQ(detail::effective_sample_size({0.25, 0.25, 0.25, 0.25}), 4.0);
  EXPECT_DOUBLE_EQ(detail::effective_sample_size({1.0, 0.0, 0.0}), 1.0);
}

TEST(Localization, BeamModelPrefersTheExpectedRange) {
  const detail::BeamLikelihood model(BeamModel{}, 3.0);
  EXPECT_GT(model.log_likelihood(4.0, 4.0), model.log_likelihood(4.3, 4.0));
  EXPECT_GT(model.log_likelihood(4.3, 4.0), model.log_likelihood(6.0, 4.0));
  // A reading short of the expected range (clutter) is likelier than one beyond it.
  EXPECT_GT(model.log_likelihood(2.0, 4.0), model.log_likelihood(6.0, 4.0));
  // Max readings: likely where the map predicts nothing within range.
  EXPECT_GT(model.log_likelihood(30.0, 30.0), model.log_likelihood(30.0, 4.0));
  EXPECT_TRUE(model.explains(4.4, 4.0));
  EXPECT_FALSE(model.explains(4.6, 4.0));
  EXPECT_TRUE(model.explains(20.0, 16.0));  // both beyond the 15 m max range
  // castRay answers the voxel's centre; the reading ends on its face.
  EXPECT_FLOAT_EQ(detail::range_to_voxel_face({0, 0, 0}, {1, 0, 0}, {2.05f, 0.05f, 0.05f}, 0.1), 2.0f);
  EXPECT_NEAR(detail::range_to_voxel_face({0, 0, 0}, {1, 0, 0}, {0.05f, 0.05f, 0.05f}, 0.1), 0.0, 1e-6);  // inside
}

}  // namespace
}  // namespace octoray
