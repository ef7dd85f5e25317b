// SPDX-License-Identifier: BSD-3-Clause
// Roll-pitch-yaw conversions in octomath's convention and the errors of a trajectory.
#include <octoray/localization.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace octoray {

namespace {

double wrapped_abs_angle(double angle_rad) {
  return std::abs(std::remainder(angle_rad, 2.0 * std::numbers::pi));
}

double rms(const std::vector<double>& values, std::size_t first) {
  double sum = 0.0;
  for (std::size_t i = first; i < values.size(); ++i) sum += values[i] * values[i];
  return std::sqrt(sum / static_cast<double>(values.size() - first));
}

}  // namespace

Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = position_m;
  return pose;
}

TrajectoryErrors trajectory_errors(const std::vector<Eigen::Isometry3d>& estimate,
                                   const std::vector<Eigen::Isometry3d>& truth, int skip_steps) {
  if (estimate.size() != truth.size())
    throw std::invalid_argument("trajectory errors: " + std::to_string(estimate.size()) + " estimated poses but " +
                                std::to_string(truth.size()) + " true ones");
  if (skip_steps < 0 || static_cast<std::size_t>(skip_steps) >= truth.size())
    throw std::invalid_argument("trajectory errors: skipping " + std::to_string(skip_steps) + " of " +
                                std::to_string(truth.size()) + " steps leaves none");
  TrajectoryErrors errors;
  errors.skip_steps = skip_steps;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    errors.position_error_m.push_back((estimate[i].translation() - truth[i].translation()).norm());
    const double yaw_difference =
        roll_pitch_yaw(estimate[i].linear()).z() - roll_pitch_yaw(truth[i].linear()).z();
    errors.yaw_error_rad.push_back(wrapped_abs_angle(yaw_difference));
    const Eigen::AngleAxisd relative(Eigen::Matrix3d(truth[i].linear().transpose() * estimate[i].linear()));
    errors.rotation_error_rad.push_back(std::abs(relative.angle()));
  }
  const auto first = static_cast<std::size_t>(skip_steps);
  errors.position_rms_m = rms(errors.position_error_m, first);
  errors.yaw_rms_rad = rms(errors.yaw_error_rad, first);
  errors.rotation_rms_rad = rms(errors.rotation_error_rad, first);
  errors.position_max_m =
      *std::max_element(errors.position_error_m.begin() + skip_steps, errors.position_error_m.end());
  return errors;
}

}  // namespace octoray
