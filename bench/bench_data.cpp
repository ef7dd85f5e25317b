// SPDX-License-Identifier: BSD-3-Clause
#include "bench_data.hpp"

#include <octomap/ScanGraph.h>

#include <malloc.h>
#include <stdexcept>

namespace octoray::bench {

const std::vector<Scan>& ouster_scans() {
  static const std::vector<Scan> scans = [] {
    octomap::ScanGraph graph;
    const std::string path = std::string(OCTORAY_BENCH_DATA_DIR) + "/ouster-os1-128/scans.graph";
    if (!graph.readBinary(path)) throw std::runtime_error("cannot read " + path);
    std::vector<Scan> result;
    for (octomap::ScanNode* node : graph) {
      const octomath::Pose6D pose = node->pose;
      const octomap::point3d origin = pose.transform(pose.inv().transform(pose.trans()));
      octomap::Pointcloud cloud(*node->scan);
      cloud.transform(pose);
      Scan scan;
      scan.origin_world = Eigen::Vector3f(origin.x(), origin.y(), origin.z());
      for (const auto& p : cloud) scan.points_world.emplace_back(p.x(), p.y(), p.z());
      result.push_back(std::move(scan));
    }
    return result;
  }();
  return scans;
}

std::size_t heap_bytes_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;  // small chunks plus blocks malloc maps directly
}

MapConfig config_at(double resolution_m, double max_range_m) {
  MapConfig config;
  config.resolution_m = resolution_m;
  config.max_range_m = max_range_m;
  return config;
}

}  // namespace octoray::bench
