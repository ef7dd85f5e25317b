// SPDX-License-Identifier: BSD-3-Clause
// The point cloud map: every kept point in the PLY, in order; the voxel filter keeps the
// first point of each voxel and only that.
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>
#include <octoray/point_cloud_map.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

namespace octoray {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

std::vector<Eigen::Vector3f> read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t count = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) count = std::stoul(line.substr(15));
  std::vector<Eigen::Vector3f> points(count);
  in.read(reinterpret_cast<char*>(points.data()), static_cast<std::streamsize>(count * sizeof(Eigen::Vector3f)));
  EXPECT_TRUE(in.good()) << path;
  EXPECT_EQ(in.peek(), std::char_traits<char>::eof()) << path;
  return points;
}

bool in_range(const Scan& scan, const Eigen::Vector3f& p, double max_range_m) {
  const Eigen::Vector3f d = p - scan.origin_world;
  return p.allFinite() && (max_range_m < 0 || float(std::sqrt(double(d.squaredNorm()))) <= max_range_m);
}

TEST(PointCloudMap, KeepsEveryPointInRangeInOrder) {
  test::ScratchDir dir;
  PointCloudMap map(0.0, 20.0);
  std::vector<Eigen::Vector3f> expected;
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) {
    map.insert(*scan);
    for (const auto& p : scan->points_world)
      if (in_range(*scan, p, 20.0)) expected.push_back(p);
  }
  ASSERT_GT(expected.size(), 100000u);
  EXPECT_EQ(map.point_count(), expected.size());
  EXPECT_EQ(map.memory_bytes(), 0u);
  EXPECT_EQ(map.spool_bytes(), expected.size() * 12);
  map.write_ply(dir / "cloud.ply");
  EXPECT_EQ(read_ply(dir / "cloud.ply"), expected);
}

TEST(PointCloudMap, VoxelFilterKeepsTheFirstPointOfEachVoxel) {
  test::ScratchDir dir;
  const double voxel_m = 0.5;
  PointCloudMap map(voxel_m);
  std::vector<Eigen::Vector3f> expected;
  std::set<std::array<long, 3>> voxels;
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) {
    map.insert(*scan);
    for (const auto& p : scan->points_world) {
      if (!in_range(*scan, p, -1.0)) continue;
      const std::array<long, 3> v = {long(std::floor(p.x() * (1.0 / voxel_m))), long(std::floor(p.y() * (1.0 / voxel_m))),
                                     long(std::floor(p.z() * (1.0 / voxel_m)))};
      if (voxels.insert(v).second) expected.push_back(p);
    }
  }
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(map.point_count(), expected.size());
  EXPECT_GT(map.memory_bytes(), expected.size() * 24);
  map.write_ply(dir / "thin.ply");
  EXPECT_EQ(read_ply(dir / "thin.ply"), expected);
}

TEST(PointCloudMap, BadParametersAndUnwritablePath) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PointCloudMap(-0.1), std::invalid_argument);
  EXPECT_THROW(PointCloudMap{nan}, std::invalid_argument);
  EXPECT_THROW((PointCloudMap{0.1, nan}), std::invalid_argument);
  test::ScratchDir dir;
  PointCloudMap map;
  Scan scan;
  scan.points_world = {{1.0f, 2.0f, 3.0f}};
  map.insert(scan);
  EXPECT_THROW(map.write_ply(dir / "missing" / "cloud.ply"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace octoray
