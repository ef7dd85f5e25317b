// SPDX-License-Identifier: BSD-3-Clause
// The spinning-LiDAR model: beam directions, OctoMap castRay against the world, noise.
#include <octoray/simulate.hpp>

#include "sim/random.hpp"
#include "sim/trajectory.hpp"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

namespace octoray {

struct LidarSimulator::Impl {
  std::unique_ptr<octomap::OcTree> world;
  std::optional<Bounds> world_bounds;
  std::mt19937_64 rng;
  std::vector<Eigen::Vector3d> directions_sensor;  ///< unit vectors, azimuth-major
  std::vector<double> noise_m;                     ///< scratch: this scan's range noise
};

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

/// Column by column, as a spinning sensor fires: all channels at one azimuth, then the next.
std::vector<Eigen::Vector3d> beam_directions(const LidarModel& model) {
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(static_cast<std::size_t>(model.beams) * model.azimuths);
  for (int a = 0; a < model.azimuths; ++a) {
    const double azimuth = 2.0 * std::numbers::pi * a / model.azimuths;
    for (int b = 0; b < model.beams; ++b) {
      const double t = model.beams == 1 ? 0.5 : static_cast<double>(b) / (model.beams - 1);
      const double elevation = radians(model.fov_min_deg + t * (model.fov_max_deg - model.fov_min_deg));
      directions.emplace_back(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                              std::sin(elevation));
    }
  }
  return directions;
}

}  // namespace

LidarSimulator::LidarSimulator(const Octree& world, const LidarModel& model, uint64_t seed)
    : model_(model), impl_(std::make_unique<Impl>()) {
  validate(model);
  impl_->world = world.to_octomap();
  impl_->world_bounds = world.metric_bounds();
  impl_->rng.seed(seed);
  impl_->directions_sensor = beam_directions(model);
}

LidarSimulator::~LidarSimulator() = default;

bool LidarSimulator::is_free(const Eigen::Vector3d& position_m, double clearance_m) const {
  const octomap::OcTree& world = *impl_->world;
  const octomap::point3d p(position_m.x(), position_m.y(), position_m.z());
  // Unknown space may be outside the building, so a pose must be in space seen free.
  const octomap::OcTreeNode* node = world.search(p);
  if (node == nullptr || world.isNodeOccupied(node)) return false;
  const octomap::point3d half(clearance_m, clearance_m, clearance_m);
  for (auto it = world.begin_leafs_bbx(p - half, p + half), end = world.end_leafs_bbx(); it != end; ++it)
    if (world.isNodeOccupied(*it)) return false;
  return true;
}

std::vector<SensorPose> LidarSimulator::plan_trajectory(const TrajectoryOptions& options) const {
  validate(options);
  if (!impl_->world_bounds) throw std::runtime_error("the world map is empty");
  return detail::plan_free_path(
      [&](const Eigen::Vector3d& p) { return is_free(p, options.clearance_m); }, *impl_->world_bounds, options);
}

SimulatedScan LidarSimulator::scan(const SensorPose& pose) {
  const std::size_t beam_count = impl_->directions_sensor.size();
  // Drawn serially in beam order, so the parallel cast below cannot change the values.
  impl_->noise_m.assign(beam_count, 0.0);
  if (model_.range_noise_m > 0.0)
    for (double& noise : impl_->noise_m) noise = model_.range_noise_m * detail::standard_normal(impl_->rng);

  // The same float pose graph2tree applies to the points, so rays and points agree.
  const octomath::Pose6D T_world_sensor(pose.position_m.x(), pose.position_m.y(), pose.position_m.z(),
                                        pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
  const octomap::point3d origin = T_world_sensor.trans();
  std::vector<double> range_m(beam_count, -1.0);  // negative: no hit
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, beam_count, 1024), [&](const auto& beams) {
    for (std::size_t i = beams.begin(); i != beams.end(); ++i) {
      const Eigen::Vector3d& d = impl_->directions_sensor[i];
      const octomap::point3d direction = T_world_sensor.rot().rotate(octomap::point3d(d.x(), d.y(), d.z()));
      octomap::point3d hit_centre, surface;
      if (!impl_->world->castRay(origin, direction, hit_centre, /*ignoreUnknownCells=*/true, model_.max_range_m))
        continue;
      if (!impl_->world->getRayIntersection(origin, direction, hit_centre, surface)) surface = hit_centre;
      const double range = (surface - origin).norm();
      if (range <= model_.max_range_m) range_m[i] = range;
    }
  });

  SimulatedScan result;
  result.pose = pose;
  result.beams_cast = beam_count;
  result.points_sensor.reserve(beam_count);
  for (std::size_t i = 0; i < beam_count; ++i) {
    double range = range_m[i];
    if (range < 0.0) {
      ++result.misses;
      if (model_.misses == MissPolicy::drop) continue;
      range = model_.max_range_m + kMissBeyondMaxRange_m;
    } else {
      range = std::max(0.0, range + impl_->noise_m[i]);
    }
    result.points_sensor.push_back((impl_->directions_sensor[i] * range).cast<float>());
  }
  return result;
}

}  // namespace octoray
