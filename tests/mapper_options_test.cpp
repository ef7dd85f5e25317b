// SPDX-License-Identifier: BSD-3-Clause
// MapConfig's bounding box, discretize and lazy_eval against the same OctoMap settings
// and insertPointCloud arguments, on every backend.
#include "support/backend_test.hpp"
#include "support/octomap_oracle.hpp"
#include "support/octomap_tree_compare.hpp"

#include <octoray/mapper.hpp>

#include <limits>

namespace octoray::test {
namespace {

std::vector<Scan> ouster_scans(std::size_t stride) {
  static const std::vector<Scan> scans = load_graph_as_graph2tree(test_data_dir() + "/ouster-os1-128/scans.graph");
  std::vector<Scan> decimated;
  for (const Scan& scan : scans) {
    Scan& d = decimated.emplace_back();
    d.origin_world = scan.origin_world;
    for (std::size_t i = 0; i < scan.points_world.size(); i += stride) d.points_world.push_back(scan.points_world[i]);
  }
  return decimated;
}

std::unique_ptr<octomap::OcTree> octomap_with_options(const std::vector<Scan>& scans, const MapConfig& config) {
  auto tree = make_octomap_tree(config);
  if (config.bbx) {
    octomap::point3d min = to_point3d(config.bbx->min_m), max = to_point3d(config.bbx->max_m);
    tree->setBBXMin(min);
    tree->setBBXMax(max);
    tree->useBBXLimit(true);
  }
  for (const Scan& scan : scans)
    tree->insertPointCloud(to_pointcloud(scan.points_world), to_point3d(scan.origin_world), config.max_range_m,
                           config.lazy_eval, config.discretize);
  return tree;
}

MapConfig ouster_config() {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  return config;
}

BoundingBox ouster_box() { return BoundingBox{{-18.0f, -12.3f, -2.1f}, {21.7f, 15.0f, 1.5f}}; }

class MapperOptionsTest : public BackendTest {
 protected:
  void expect_same_as_octomap(const MapConfig& config, std::size_t stride) {
    const std::vector<Scan> scans = ouster_scans(stride);
    Mapper mapper(config, MapperOptions{GetParam(), 2, -1});
    for (const Scan& scan : scans) mapper.insert(scan);
    const auto expected = octomap_with_options(scans, config);
    ASSERT_GT(expected->size(), 1000u);
    expect_same_tree(*expected, *mapper.tree().to_octomap(), "after the scans");
    if (!config.lazy_eval) return;
    expected->updateInnerOccupancy();
    mapper.tree().update_inner_occupancy();
    expect_same_tree(*expected, *mapper.tree().to_octomap(), "after update_inner_occupancy");
  }
};

TEST_P(MapperOptionsTest, BoundingBox) {
  MapConfig config = ouster_config();
  config.bbx = ouster_box();
  if (GetParam() == Backend::vulkan) {
    EXPECT_THROW(Mapper(config, MapperOptions{GetParam(), 2, -1}), InvalidConfig);
    return;
  }
  expect_same_as_octomap(config, 8);
}

TEST_P(MapperOptionsTest, Discretize) {
  MapConfig config = ouster_config();
  config.discretize = true;
  expect_same_as_octomap(config, 8);
}

TEST_P(MapperOptionsTest, LazyEval) {
  MapConfig config = ouster_config();
  config.lazy_eval = true;
  expect_same_as_octomap(config, 8);
}

TEST_P(MapperOptionsTest, AllTogether) {
  if (GetParam() == Backend::vulkan) GTEST_SKIP() << "vulkan refuses a bounding box (BoundingBox checks it)";
  MapConfig config = ouster_config();
  config.bbx = ouster_box();
  config.discretize = true;
  config.lazy_eval = true;
  config.prob_hit = 0.8;
  config.clamp_max = 0.9;
  expect_same_as_octomap(config, 6);
}

TEST(MapConfigBoundingBox, Validated) {
  auto field_of = [](const BoundingBox& box) {
    MapConfig config;
    config.bbx = box;
    try {
      validate(config);
    } catch (const InvalidConfig& error) {
      return error.field();
    }
    return std::string("accepted");
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(field_of(BoundingBox{{0, 0, 0}, {1, 1, 1}}), "accepted");
  EXPECT_EQ(field_of(BoundingBox{{0, nan, 0}, {1, 1, 1}}), "bbx");
  EXPECT_EQ(field_of(BoundingBox{{0, 2, 0}, {1, 1, 1}}), "bbx");
  EXPECT_EQ(field_of(BoundingBox{{0, 0, 0}, {1, 1, 4000.0f}}), "bbx");  // beyond the keys at 0.1 m
}

INSTANTIATE_TEST_SUITE_P(Backends, MapperOptionsTest, ::testing::ValuesIn(all_backends()), backend_name);

}  // namespace
}  // namespace octoray::test
