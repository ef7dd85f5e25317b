// SPDX-License-Identifier: BSD-3-Clause
#include "support/octomap_oracle.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace octoray::test {

std::unique_ptr<octomap::OcTree> make_octomap_tree(const MapConfig& config) {
  auto tree = std::make_unique<octomap::OcTree>(config.resolution_m);
  tree->setProbHit(config.prob_hit);
  tree->setProbMiss(config.prob_miss);
  tree->setClampingThresMin(config.clamp_min);
  tree->setClampingThresMax(config.clamp_max);
  tree->setOccupancyThres(config.occupancy_threshold);
  return tree;
}

void octomap_insert(octomap::OcTree& tree, const Scan& scan, double max_range_m) {
  octomap::Pointcloud cloud;
  cloud.reserve(scan.points_world.size());
  for (const auto& p : scan.points_world) cloud.push_back(p.x(), p.y(), p.z());
  const octomap::point3d origin(scan.origin_world.x(), scan.origin_world.y(), scan.origin_world.z());
  tree.insertPointCloud(cloud, origin, max_range_m, false, false);
}

std::unique_ptr<octomap::OcTree> octomap_map(const std::vector<Scan>& scans, const MapConfig& config) {
  auto tree = make_octomap_tree(config);
  for (const Scan& scan : scans) octomap_insert(*tree, scan, config.max_range_m);
  return tree;
}

std::string octomap_ot_bytes(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

std::string octomap_bt_bytes(const octomap::OcTree& tree) {
  octomap::OcTree copy(tree);
  std::ostringstream out;
  copy.writeBinary(out);
  return out.str();
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace octoray::test

#include <octomap/ScanGraph.h>

namespace octoray::test {

std::vector<Scan> load_graph_as_graph2tree(const std::string& path) {
  octomap::ScanGraph graph;
  if (!graph.readBinary(path)) throw std::runtime_error("cannot read " + path);
  std::vector<Scan> scans;
  for (octomap::ScanNode* node : graph) {
    // graph2tree: points by the node pose, origin by pose.transform(pose.inv().transform(t)).
    const octomath::Pose6D pose = node->pose;
    const octomap::point3d sensor = pose.inv().transform(pose.trans());
    const octomap::point3d origin = pose.transform(sensor);
    Scan scan;
    scan.origin_world = Eigen::Vector3f(origin.x(), origin.y(), origin.z());
    octomap::Pointcloud cloud(*node->scan);
    cloud.transform(pose);
    scan.points_world.reserve(cloud.size());
    for (const auto& p : cloud) scan.points_world.emplace_back(p.x(), p.y(), p.z());
    scans.push_back(std::move(scan));
  }
  return scans;
}

std::string test_data_dir() { return OCTORAY_TEST_DATA_DIR; }

}  // namespace octoray::test
