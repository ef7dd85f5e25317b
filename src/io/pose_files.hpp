// SPDX-License-Identifier: BSD-3-Clause
// Sensor poses given as text: KITTI's poses.txt (one 3x4 [R|t] a line) and a 4x4 matrix
// file, both applied to points in float arithmetic.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace octoray::detail {

/// A rigid transform T_world_sensor in float, applied exactly as written in apply():
/// world_i = ((R_i0 * x + R_i1 * y) + R_i2 * z) + t_i, each step rounded to float, so the
/// result is the same on every machine (the library builds with -ffp-contract=off).
struct PoseF {
  float rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  float translation_m[3] = {0, 0, 0};

  Eigen::Vector3f apply(const Eigen::Vector3f& p_sensor) const {
    Eigen::Vector3f p_world;
    for (int i = 0; i < 3; ++i) {
      float sum = rotation[i][0] * p_sensor.x();
      sum += rotation[i][1] * p_sensor.y();
      sum += rotation[i][2] * p_sensor.z();
      p_world[i] = sum + translation_m[i];
    }
    return p_world;
  }
};

/// Line `line_index` (0-based) of KITTI's poses.txt: 12 numbers, row-major [R|t]. `scan_name`
/// only labels errors; a missing file, a missing line or a bad line is an IoError naming
/// poses.txt and the line (1-based, as editors count).
PoseF read_kitti_pose(const std::filesystem::path& poses_path, std::size_t line_index,
                      const std::string& scan_name);

/// A 4x4 row-major matrix (16 numbers, any line breaks, '#' comments) whose last row is
/// 0 0 0 1, as small_gicp's T_target_source.txt.
PoseF read_pose_matrix(const std::filesystem::path& path);

/// The frame of a scan file that holds no pose (.ply, .xyz): the optional pose file of
/// the options, and the sensor origin carried into the world by it.
struct OptionalPose {
  std::optional<PoseF> T_world_sensor;
  Eigen::Vector3f origin_world = Eigen::Vector3f::Zero();

  OptionalPose() = default;
  OptionalPose(const std::optional<std::filesystem::path>& pose_file, const Eigen::Vector3f& origin_sensor) {
    if (pose_file) T_world_sensor = read_pose_matrix(*pose_file);
    origin_world = to_world(origin_sensor);
  }
  Eigen::Vector3f to_world(const Eigen::Vector3f& p_sensor) const {
    return T_world_sensor ? T_world_sensor->apply(p_sensor) : p_sensor;
  }
};

}  // namespace octoray::detail
