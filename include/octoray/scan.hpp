// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <vector>

namespace octoray {

/// @brief One range scan in the world frame: the sensor origin and its float end points.
struct Scan {
  Eigen::Vector3f origin_world = Eigen::Vector3f::Zero();
  std::vector<Eigen::Vector3f> points_world;
};

}  // namespace octoray
