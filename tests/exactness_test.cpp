// SPDX-License-Identifier: BSD-3-Clause
// Every backend writes the .ot and .bt bytes that liboctomap writes for the same scans.
#include "support/octomap_oracle.hpp"
#include "support/backend_test.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

namespace octoray {
namespace {

std::string octoray_bytes(const Octree& tree, const std::string& extension) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("octoray_exactness_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                     std::to_string(reinterpret_cast<uintptr_t>(&tree)) + extension);
  write_tree(tree, path);
  std::string bytes = test::read_file_bytes(path.string());
  std::filesystem::remove(path);
  return bytes;
}

class ExactnessTest : public test::BackendTest {
 protected:
  void expect_same_as_octomap(const std::vector<Scan>& scans, const MapConfig& config) {
    Mapper mapper(config, MapperOptions{GetParam(), 0, -1});
    for (const Scan& scan : scans) mapper.insert(scan);
    const auto reference = test::octomap_map(scans, config);
    const std::string expected_ot = test::octomap_ot_bytes(*reference);
    const std::string expected_bt = test::octomap_bt_bytes(*reference);
    EXPECT_EQ(mapper.tree().node_count(), reference->size());
    EXPECT_TRUE(octoray_bytes(mapper.tree(), ".ot") == expected_ot) << ".ot bytes differ";
    EXPECT_TRUE(octoray_bytes(mapper.tree(), ".bt") == expected_bt) << ".bt bytes differ";
  }
};

MapConfig config_at(double resolution_m, double max_range_m) {
  MapConfig config;
  config.resolution_m = resolution_m;
  config.max_range_m = max_range_m;
  return config;
}

TEST_P(ExactnessTest, SphericalScan) {
  const auto scans = test::load_graph_as_graph2tree(
      "/usr/share/doc/liboctomap-dev/examples/data/spherical_scan.graph");
  expect_same_as_octomap(scans, config_at(0.1, -1.0));
  expect_same_as_octomap(scans, config_at(0.05, 2.0));
}

TEST_P(ExactnessTest, OusterAt20cm) {
  const auto scans = test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph");
  expect_same_as_octomap(scans, config_at(0.2, 30.0));
  expect_same_as_octomap(scans, config_at(0.2, -1.0));
}

// Rays along voxel borders, axes and diagonals, from origins on borders.
TEST_P(ExactnessTest, RaysOnVoxelBorders) {
  const double res = 0.1;
  std::vector<Scan> scans;
  for (const float origin_coord : {0.0f, 0.1f, -0.3f, 0.05f}) {
    Scan scan;
    scan.origin_world = Eigen::Vector3f(origin_coord, -origin_coord, 0.0f);
    for (int i = -20; i <= 20; ++i) {
      for (int j = -20; j <= 20; j += 5) {
        const float a = static_cast<float>(i * res), b = static_cast<float>(j * res);
        scan.points_world.emplace_back(a, b, 0.0f);          // in the z = 0 border plane
        scan.points_world.emplace_back(a, a, b);             // diagonals
        scan.points_world.emplace_back(a, 0.0f, 0.0f);       // along the x axis
        scan.points_world.emplace_back(0.0f, 0.0f, b);       // along the z axis
        scan.points_world.emplace_back(a + 0.05f, b, 1.5f);  // through voxel centres
      }
    }
    scans.push_back(scan);
  }
  expect_same_as_octomap(scans, config_at(res, -1.0));
  expect_same_as_octomap(scans, config_at(res, 1.0));
}

TEST_P(ExactnessTest, DegenerateRaysAndKeyRange) {
  const double res = 0.5;
  const float edge = static_cast<float>(32768 * res);  // first coordinate outside the key range
  Scan scan;
  scan.origin_world = Eigen::Vector3f(0.2f, 0.2f, 0.2f);
  scan.points_world = {
      {0.3f, 0.3f, 0.3f},            // end voxel == origin voxel
      {0.2f, 0.2f, 0.2f},            // the origin itself
      {edge, 0.0f, 0.0f},            // just outside the key range: dropped
      {edge - 0.25f, 0.0f, 0.0f},    // last voxel inside
      {-edge, 1.0f, 1.0f},           // first voxel inside on the negative side
      {-edge - 1.0f, 0.0f, 0.0f},    // outside
      {1e30f, 0.0f, 0.0f},           // far outside
      {3.0f, -4.0f, 12.0f},
      // Non-finite points: skipped by octoray, and OctoMap's checks drop them too.
      {std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f},
      {1.0f, std::numeric_limits<float>::infinity(), 1.0f},
      {1.0f, 1.0f, -std::numeric_limits<float>::infinity()},
  };
  expect_same_as_octomap({scan}, config_at(res, -1.0));
  expect_same_as_octomap({scan}, config_at(res, 0.0));   // max range 0: only cut rays
  expect_same_as_octomap({scan}, config_at(res, 5.0));

  Mapper mapper(config_at(res, -1.0), MapperOptions{GetParam(), 0});
  mapper.insert(scan);
  EXPECT_EQ(mapper.stats().non_finite_points, 3u);
  EXPECT_EQ(mapper.stats().dropped_rays, 3u);  // the three end points outside the key range
}

TEST_P(ExactnessTest, RepeatedScansReachClampAndPrune) {
  // Many identical scans drive voxels to the clamp bounds, where updates exit early and
  // equal siblings prune.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f);
  Scan scan;
  for (int i = 0; i < 3000; ++i) scan.points_world.emplace_back(coord(rng), coord(rng), coord(rng) * 0.2f - 1.0f);
  for (int i = 0; i < 400; ++i) scan.points_world.emplace_back(2.0f + i * 0.001f, 0.5f, 0.5f);
  std::vector<Scan> scans(12, scan);
  expect_same_as_octomap(scans, config_at(0.25, -1.0));
  MapConfig tight = config_at(0.25, 4.0);
  tight.clamp_min = 0.3;
  tight.clamp_max = 0.8;
  tight.prob_hit = 0.9;
  tight.prob_miss = 0.2;
  expect_same_as_octomap(scans, tight);
}

INSTANTIATE_TEST_SUITE_P(Backends, ExactnessTest, ::testing::ValuesIn(all_backends()), test::backend_name);

}  // namespace
}  // namespace octoray
