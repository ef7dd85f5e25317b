// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's binary ScanGraph (.graph), read one node at a time as it is stored: points in
// the sensor frame and the node's pose. The scan reader poses them for mapping; the
// localization reads the poses as odometry.
#pragma once

#include "io/binary_file.hpp"

#include <octomap/math/Pose6D.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace octoray::detail {

/// One ScanGraph node: its points in the sensor frame and T_world_sensor, both in float
/// as octomath's readBinary casts them.
struct GraphNode {
  std::vector<Eigen::Vector3f> points_sensor;
  octomath::Pose6D T_world_sensor;
};

class GraphNodeReader {
 public:
  /// Opens `path` and reads the node count (throws IoError when it cannot be a .graph).
  explicit GraphNodeReader(const std::filesystem::path& path);

  /// The next node, or nothing after the last; throws IoError naming the byte offset.
  std::optional<GraphNode> next();
  std::uint32_t node_count() const { return node_count_; }
  const std::string& name() const { return file_.name(); }

 private:
  void expect_tag(const unsigned char* bytes, std::int32_t expected, std::uint64_t offset,
                  const std::string& what) const;
  void read_points(std::uint32_t point_count, const std::string& node, std::vector<Eigen::Vector3f>& points);
  octomath::Pose6D read_pose(const std::string& node);

  BinaryFile file_;
  std::uint32_t node_count_ = 0;
  std::uint32_t nodes_read_ = 0;
  std::vector<unsigned char> buffer_;
};

}  // namespace octoray::detail
