// SPDX-License-Identifier: BSD-3-Clause
// Streams simulated scans into ScanGraph::writeBinary's layout one node at a time, so a
// log of any size needs the memory of one scan:
//   uint32 n | node_1 .. node_n (ScanNode::writeBinary) | uint32 m | edge_1 .. edge_m
// written by hand where octomap's writers would print progress on stdout.
#include <octoray/simulate.hpp>

#include "io/atomic_file.hpp"

#include <octomap/ScanGraph.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace octoray {

namespace {

octomath::Pose6D to_pose6d(const SensorPose& pose) {
  return octomath::Pose6D(pose.position_m.x(), pose.position_m.y(), pose.position_m.z(), pose.roll_rad,
                          pose.pitch_rad, pose.yaw_rad);
}

void write_u32(std::ostream& out, std::uint32_t value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

/// Pointcloud::writeBinary's bytes (uint32 count, then per point int32 3 and 3 doubles)
/// without its progress lines on stdout and without copying into a Pointcloud.
void write_points(std::ostream& out, const std::vector<Eigen::Vector3f>& points) {
  write_u32(out, static_cast<std::uint32_t>(points.size()));
  std::vector<char> bytes(points.size() * (sizeof(std::int32_t) + 3 * sizeof(double)));
  char* at = bytes.data();
  for (const Eigen::Vector3f& p : points) {
    const std::int32_t three = 3;
    const double xyz[3] = {p.x(), p.y(), p.z()};
    std::memcpy(at, &three, sizeof three);
    std::memcpy(at + sizeof three, xyz, sizeof xyz);
    at += sizeof three + sizeof xyz;
  }
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

void simulate_to_graph(LidarSimulator& simulator, const std::vector<SensorPose>& trajectory,
                       const std::filesystem::path& output,
                       const std::function<void(const SimulatedScan&)>& on_scan) {
  if (trajectory.empty()) throw std::invalid_argument("the trajectory has no poses");
  if (trajectory.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("a .graph holds at most 2^32 - 1 scans");
  detail::write_atomically(output, [&](std::ostream& out) {
    write_u32(out, static_cast<std::uint32_t>(trajectory.size()));
    for (std::size_t id = 0; id < trajectory.size(); ++id) {
      const SimulatedScan scan = simulator.scan(trajectory[id]);
      // ScanNode::writeBinary's layout: points | pose | uint32 id.
      write_points(out, scan.points_sensor);
      to_pose6d(scan.pose).writeBinary(out);
      write_u32(out, static_cast<std::uint32_t>(id));
      if (on_scan) on_scan(scan);
    }
    // A chain of odometry edges, as ScanGraph::connectPrevious() would add.
    write_u32(out, static_cast<std::uint32_t>(trajectory.size() - 1));
    for (std::size_t id = 1; id < trajectory.size(); ++id) {
      octomap::ScanNode first(nullptr, to_pose6d(trajectory[id - 1]), static_cast<unsigned>(id - 1));
      octomap::ScanNode second(nullptr, to_pose6d(trajectory[id]), static_cast<unsigned>(id));
      const octomap::ScanEdge edge(&first, &second, first.pose.inv() * second.pose);
      edge.writeBinary(out);
    }
  });
}

}  // namespace octoray
