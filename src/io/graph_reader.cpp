// SPDX-License-Identifier: BSD-3-Clause
// The .graph scan source: each node's points posed as graph2tree poses them, with
// octomath's own Pose6D, so the floats equal graph2tree's bit for bit.
#include "io/graph_nodes.hpp"
#include "io/octomath_pose.hpp"
#include "io/scan_readers.hpp"

namespace octoray::detail {

namespace {

class GraphSource final : public ScanSource {
 public:
  explicit GraphSource(const std::filesystem::path& path) : nodes_(path) {}

  std::optional<Scan> next() override {
    std::optional<GraphNode> node = nodes_.next();
    if (!node) return std::nullopt;
    const octomath::Pose6D& T_world_sensor = node->T_world_sensor;
    Scan scan;
    scan.points_world = std::move(node->points_sensor);
    // graph2tree: Pointcloud::transform(pose) is this loop over Pose6D::transform.
    const OctomathPose pose(T_world_sensor);
    pose.transform_all(scan.points_world);
    // graph2tree takes the origin through this float round trip, not trans() itself.
    const octomath::Vector3 origin =
        T_world_sensor.transform(T_world_sensor.inv().transform(T_world_sensor.trans()));
    scan.origin_world = Eigen::Vector3f(origin.x(), origin.y(), origin.z());
    return scan;
  }

  std::optional<std::size_t> size_hint() const override { return nodes_.node_count(); }

 private:
  GraphNodeReader nodes_;
};

}  // namespace

std::unique_ptr<ScanSource> open_graph_source(const std::filesystem::path& path) {
  return std::make_unique<GraphSource>(path);
}

}  // namespace octoray::detail
