// SPDX-License-Identifier: BSD-3-Clause
// A .graph as the localization reads it: points left in the sensor frame, node poses as
// odometry. NaN is refused here, where the file and node are known, not deep in the filter.
#include <octoray/io.hpp>
#include <octoray/localization.hpp>

#include "io/graph_nodes.hpp"

#include <cmath>
#include <string>

namespace octoray {

namespace {

Eigen::Isometry3d to_isometry(const octomath::Pose6D& pose) {
  const octomath::Quaternion& q = pose.rot();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.u(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.x(), pose.y(), pose.z());
  return T;
}

bool pose_is_finite(const octomath::Pose6D& pose) {
  const octomath::Quaternion& q = pose.rot();
  for (double v : {double(pose.x()), double(pose.y()), double(pose.z()), double(q.u()), double(q.x()), double(q.y()),
                   double(q.z())})
    if (!std::isfinite(v)) return false;
  return q.norm() > 0.0;
}

}  // namespace

std::vector<LocalizationScan> read_localization_scans(const std::filesystem::path& path) {
  detail::GraphNodeReader reader(path);
  std::vector<LocalizationScan> scans;
  scans.reserve(reader.node_count());
  while (std::optional<detail::GraphNode> node = reader.next()) {
    const std::string where = reader.name() + ": node " + std::to_string(scans.size());
    if (!pose_is_finite(node->T_world_sensor)) throw IoError(where + ": the pose is not finite (NaN, Inf or a zero rotation)");
    for (std::size_t i = 0; i < node->points_sensor.size(); ++i)
      if (!node->points_sensor[i].allFinite())
        throw IoError(where + ": point " + std::to_string(i) + " is not finite (NaN or Inf)");
    LocalizationScan scan;
    scan.T_world_sensor_odometry = to_isometry(node->T_world_sensor);
    scan.points_sensor = std::move(node->points_sensor);
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace octoray
