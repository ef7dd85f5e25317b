// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/config.hpp>
#include <octoray/octree.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

namespace octoray {

/// @brief What a beam that hits nothing within max range returns.
enum class MissPolicy {
  drop,              ///< no point, as a real LiDAR reports no return
  beyond_max_range,  ///< a point kMissBeyondMaxRange_m past max range along the beam
};

/// @brief How far past max range a miss is placed with MissPolicy::beyond_max_range, so
/// that mapping with the same (or a smaller) max range treats it as a max-range ray.
inline constexpr double kMissBeyondMaxRange_m = 0.01;

/// @brief A spinning LiDAR: `beams` channels at elevations evenly spaced over
/// [fov_min_deg, fov_max_deg], each sampled at `azimuths` angles over a full turn.
struct LidarModel {
  int beams = 64;
  int azimuths = 1600;
  double fov_min_deg = -22.5;
  double fov_max_deg = 22.5;
  double max_range_m = 30.0;
  double range_noise_m = 0.0;  ///< standard deviation of Gaussian noise added to each range
  MissPolicy misses = MissPolicy::drop;
};

/// @brief Beams of one scan at most (beams x azimuths): 16.7 million, 400 MB of directions.
inline constexpr std::uint64_t kMaxBeamsPerScan = std::uint64_t{1} << 24;
/// @brief Scans of the automatic trajectory at most.
inline constexpr int kMaxTrajectoryScans = 1000000;

/// @brief Checks beams, azimuths >= 1 with beams x azimuths <= kMaxBeamsPerScan,
/// -90 <= fov_min_deg <= fov_max_deg <= 90, max_range_m > 0, range_noise_m >= 0, all finite.
/// @throws InvalidConfig naming the field.
void validate(const LidarModel& model);

/// @brief A sensor pose T_world_sensor as octomath::Pose6D holds it (x y z roll pitch yaw).
struct SensorPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

/// @brief The automatic trajectory: the longest shortest path through the largest connected
/// region of free space at the sensor height, sampled at `scans` evenly spaced poses.
struct TrajectoryOptions {
  int scans = 50;
  double sensor_height_m = 1.2;  ///< above the lowest face of the world's bounds
  double grid_step_m = 0.4;      ///< cell size of the 2D planning grid
  double clearance_m = 0.4;      ///< no occupied voxel within this box half-width of a pose
};

/// @brief Checks 1 <= scans <= kMaxTrajectoryScans, sensor_height_m finite, grid_step_m > 0,
/// clearance_m >= 0. @throws InvalidConfig naming the field.
void validate(const TrajectoryOptions& options);

/// @brief One simulated scan: points in the sensor frame, as a ScanNode stores them.
struct SimulatedScan {
  SensorPose pose;
  std::vector<Eigen::Vector3f> points_sensor;
  std::size_t beams_cast = 0;
  std::size_t misses = 0;  ///< beams without a hit (dropped or placed past max range)
};

/// @brief Casts LiDAR beams against a world map with OctoMap's castRay, unknown space
/// counting as free. Ranges end on the hit voxel's face (getRayIntersection), not its centre.
/// Deterministic: the same world, model, seed and poses give the same points on any thread
/// count, since the noise is drawn in beam order from std::mt19937_64 by hand-written
/// (Box-Muller) distributions rather than the standard library's.
class LidarSimulator {
 public:
  /// @throws InvalidConfig for a bad model (see validate).
  LidarSimulator(const Octree& world, const LidarModel& model, uint64_t seed);
  ~LidarSimulator();
  LidarSimulator(const LidarSimulator&) = delete;
  LidarSimulator& operator=(const LidarSimulator&) = delete;

  const LidarModel& model() const { return model_; }

  /// @brief Whether the pose lies in known free space with no occupied voxel within
  /// `clearance_m` (a box half-width).
  bool is_free(const Eigen::Vector3d& position_m, double clearance_m) const;

  /// @brief The automatic trajectory; throws InvalidConfig for bad options and
  /// std::runtime_error when the world has no free space at the sensor height.
  std::vector<SensorPose> plan_trajectory(const TrajectoryOptions& options) const;

  /// @brief Simulates the next scan of the log (each call draws the next noise values).
  SimulatedScan scan(const SensorPose& pose);

 private:
  struct Impl;
  LidarModel model_;
  std::unique_ptr<Impl> impl_;
};

/// @brief Reads poses, one a line: `x y z roll pitch yaw` (metres, radians), '#' comments.
/// Throws IoError naming the file and line on bad input.
std::vector<SensorPose> read_trajectory(const std::filesystem::path& path);

/// @brief Simulates one scan per pose and streams them to an OctoMap binary .graph
/// (ScanGraph::writeBinary's layout, chain edges between consecutive nodes), through a
/// temporary file renamed into place. `on_scan` sees each scan after it is written.
void simulate_to_graph(LidarSimulator& simulator, const std::vector<SensorPose>& trajectory,
                       const std::filesystem::path& output,
                       const std::function<void(const SimulatedScan&)>& on_scan = {});

}  // namespace octoray
