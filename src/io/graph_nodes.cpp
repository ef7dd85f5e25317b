// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's binary ScanGraph (.graph), read one node at a time so that a log larger than
// memory still maps. The layout is ScanGraph::writeBinary's, host (little) endian:
//   uint32 node_count, then per node:
//     uint32 point_count, point_count x (int32 3, 3 x double)      Pointcloud::writeBinary
//     int32 3, 3 x double translation; int32 4, 4 x double u x y z  Pose6D::writeBinary
//     uint32 id
//   then the edges, which mapping does not need.
// Doubles become floats with a plain cast, as octomath's readBinary does.
#include "io/graph_nodes.hpp"
#include "io/scan_memory.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

namespace octoray::detail {

namespace {

static_assert(std::endian::native == std::endian::little, ".graph files are read as little endian");

constexpr std::uint64_t kPointBytes = 4 + 3 * 8;
constexpr std::uint64_t kTranslationBytes = 4 + 3 * 8;
constexpr std::uint64_t kRotationBytes = 4 + 4 * 8;
constexpr std::uint64_t kIdBytes = 4;
constexpr std::uint64_t kNodeTailBytes = kTranslationBytes + kRotationBytes + kIdBytes;
constexpr std::uint64_t kMinNodeBytes = 4 + kNodeTailBytes;
// Points decoded per read; bounds the raw buffer whatever the scan size.
constexpr std::uint64_t kPointsPerChunk = 1 << 12;

double double_at(const unsigned char* bytes) {
  double value;
  std::memcpy(&value, bytes, sizeof value);
  return value;
}

std::int32_t int32_at(const unsigned char* bytes) {
  std::int32_t value;
  std::memcpy(&value, bytes, sizeof value);
  return value;
}

}  // namespace

GraphNodeReader::GraphNodeReader(const std::filesystem::path& path) : file_(path) {
  file_.read(&node_count_, sizeof node_count_, "node count");
  if (node_count_ > file_.remaining() / kMinNodeBytes)
    file_.fail_at(0, "claims " + std::to_string(node_count_) + " scan nodes but only " +
                         std::to_string(file_.remaining()) + " bytes follow (corrupt or not a .graph)");
}

std::optional<GraphNode> GraphNodeReader::next() {
  if (nodes_read_ == node_count_) return std::nullopt;
  const std::string node = "node " + std::to_string(nodes_read_);
  const std::uint64_t node_offset = file_.offset();
  std::uint32_t point_count = 0;
  file_.read(&point_count, sizeof point_count, "point count of " + node);
  if (point_count > (file_.remaining() - std::min(file_.remaining(), kNodeTailBytes)) / kPointBytes)
    file_.fail_at(node_offset, node + " claims " + std::to_string(point_count) + " points but only " +
                                   std::to_string(file_.remaining()) + " bytes are left (truncated or corrupt)");

  check_scan_fits_memory(point_count, file_.name() + ": byte " + std::to_string(node_offset) + ": " + node);
  GraphNode result;
  result.points_sensor.reserve(point_count);
  read_points(point_count, node, result.points_sensor);
  result.T_world_sensor = read_pose(node);
  std::uint32_t id = 0;  // node ids only matter to the edges
  file_.read(&id, sizeof id, "id of " + node);
  ++nodes_read_;
  return result;
}

void GraphNodeReader::expect_tag(const unsigned char* bytes, std::int32_t expected, std::uint64_t offset,
                                 const std::string& what) const {
  const std::int32_t tag = int32_at(bytes);
  if (tag != expected)
    file_.fail_at(offset, what + " starts with " + std::to_string(tag) + ", not " + std::to_string(expected) +
                              " (corrupt .graph)");
}

void GraphNodeReader::read_points(std::uint32_t point_count, const std::string& node,
                                  std::vector<Eigen::Vector3f>& points) {
  for (std::uint64_t first = 0; first < point_count; first += kPointsPerChunk) {
    const std::uint64_t count = std::min<std::uint64_t>(kPointsPerChunk, point_count - first);
    const std::uint64_t chunk_offset = file_.offset();
    buffer_.resize(count * kPointBytes);
    file_.read(buffer_.data(), buffer_.size(), "points of " + node);
    // Written through a pointer: emplace_back's capacity check kept the loop from being
    // a plain sequence of loads and conversions.
    const std::size_t start = points.size();
    points.resize(start + count);
    Eigen::Vector3f* out = points.data() + start;
    for (std::uint64_t i = 0; i < count; ++i) {
      const unsigned char* record = buffer_.data() + i * kPointBytes;
      // The message is only built for a bad tag: building it for every point cost as much
      // as decoding the point.
      if (int32_at(record) != 3)
        expect_tag(record, 3, chunk_offset + i * kPointBytes, node + " point " + std::to_string(first + i));
      out[i] = Eigen::Vector3f(static_cast<float>(double_at(record + 4)), static_cast<float>(double_at(record + 12)),
                               static_cast<float>(double_at(record + 20)));
    }
  }
}

octomath::Pose6D GraphNodeReader::read_pose(const std::string& node) {
  unsigned char bytes[kTranslationBytes + kRotationBytes];
  const std::uint64_t offset = file_.offset();
  file_.read(bytes, sizeof bytes, "pose of " + node);
  expect_tag(bytes, 3, offset, "translation of " + node);
  expect_tag(bytes + kTranslationBytes, 4, offset + kTranslationBytes, "rotation of " + node);
  const auto f = [&](std::uint64_t at) { return static_cast<float>(double_at(bytes + at)); };
  const octomath::Vector3 translation(f(4), f(12), f(20));
  const std::uint64_t q = kTranslationBytes + 4;
  const octomath::Quaternion rotation(f(q), f(q + 8), f(q + 16), f(q + 24));  // u x y z
  return octomath::Pose6D(translation, rotation);
}

}  // namespace octoray::detail
