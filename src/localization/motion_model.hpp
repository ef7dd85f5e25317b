// SPDX-License-Identifier: BSD-3-Clause
// The filter's motion update: every particle takes the odometry step, each with its own
// noise, in its own sensor frame.
#pragma once

#include <octoray/localization.hpp>

#include <cstdint>
#include <vector>

namespace octoray::detail {

/// Draws `count` poses around `center` (position noise in the world frame, rotation noise
/// applied in the sensor frame), from the streams (seed, initial_cloud, 0, i).
std::vector<Eigen::Isometry3d> draw_initial_cloud(const Eigen::Isometry3d& center, const InitialSpread& spread,
                                                  int count, std::uint64_t seed);

/// poses[i] = poses[i] * noisy(step_sensor), the noise from the stream (seed, motion, step, i).
void apply_odometry(std::vector<Eigen::Isometry3d>& poses, const Eigen::Isometry3d& step_sensor,
                    const OdometryNoise& noise, std::uint64_t seed, std::uint64_t step);

/// A rotation by small roll, pitch, yaw angles (radians), R = Rz Ry Rx.
Eigen::Matrix3d small_rotation(const Eigen::Vector3d& roll_pitch_yaw_rad);

}  // namespace octoray::detail
