// SPDX-License-Identifier: BSD-3-Clause
// The Octree's own API against octomap::OcTree on the same map.
#include "support/octomap_oracle.hpp"

#include <octoray/mapper.hpp>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <map>
#include <random>
#include <sstream>
#include <vector>

namespace octoray {
namespace {

TEST(Key, MortonRoundTripAndOrder) {
  const Key key{12345, 65535, 7};
  EXPECT_EQ(key_from_morton(morton_code(key)), key);
  // The top 3 bits are the root's child index z<<2 | y<<1 | x.
  EXPECT_EQ(morton_code(Key{0x8000, 0, 0}) >> 45, 1u);
  EXPECT_EQ(morton_code(Key{0, 0x8000, 0}) >> 45, 2u);
  EXPECT_EQ(morton_code(Key{0, 0, 0x8000}) >> 45, 4u);
}

TEST(Key, CoordToKeyMatchesOctoMap) {
  octomap::OcTree reference(0.1);
  const double inverse = 1.0 / 0.1;
  for (double c : {0.0, -0.0, 0.05, -0.05, 0.1, -0.1, 3276.75, 3276.8, -3276.8, -3276.81, 1e9, -1e9}) {
    octomap::key_type expected;
    const bool valid = reference.coordToKeyChecked(c, expected);
    const auto key = coord_to_key(c, inverse);
    ASSERT_EQ(key.has_value(), valid) << c;
    if (valid) EXPECT_EQ(*key, expected) << c;
  }
  EXPECT_FALSE(coord_to_key(std::nan(""), inverse).has_value());
}

// coord_to_key floors by truncation: negative fractions, negative whole keys and values
// just below zero are where truncation and floor part.
TEST(Key, CoordToKeyMatchesOctoMapAcrossTheRange) {
  octomap::OcTree reference(0.1);
  const double inverse = 1.0 / 0.1;
  std::vector<double> coordinates = {-1e-300, -5e-324, -0.1, -0.2, -0.3, -3276.7, -3276.75, -3276.79999};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> anywhere(-3277.0, 3277.0);
  for (int i = 0; i < 100000; ++i) coordinates.push_back(anywhere(rng));
  for (int step = -32768; step <= 32768; step += 7) coordinates.push_back(step * 0.1);
  for (double c : coordinates) {
    octomap::key_type expected;
    const bool valid = reference.coordToKeyChecked(c, expected);
    const auto key = coord_to_key(c, inverse);
    ASSERT_EQ(key.has_value(), valid) << c;
    if (valid) ASSERT_EQ(*key, expected) << c;
  }
}

class OctreeApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coord(-4.0f, 4.0f);
    Scan scan;
    scan.origin_world = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
    for (int i = 0; i < 4000; ++i) scan.points_world.emplace_back(coord(rng), coord(rng), coord(rng) * 0.3f);
    config_.resolution_m = 0.2;
    scans_ = std::vector<Scan>(6, scan);
    reference_ = test::octomap_map(scans_, config_);
    Mapper mapper(config_, MapperOptions{Backend::serial, 0});
    for (const Scan& s : scans_) mapper.insert(s);
    tree_ = std::make_unique<Octree>(mapper.tree());
  }
  static inline MapConfig config_;
  static inline std::vector<Scan> scans_;
  static inline std::unique_ptr<octomap::OcTree> reference_;
  static inline std::unique_ptr<Octree> tree_;
};

TEST_F(OctreeApiTest, CountsMatchOctoMap) {
  EXPECT_EQ(tree_->node_count(), reference_->size());
  EXPECT_EQ(tree_->leaf_count(), reference_->getNumLeafNodes());
}

TEST_F(OctreeApiTest, SearchAtEveryDepthMatchesOctoMap) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> offset(-30, 30);
  for (int i = 0; i < 2000; ++i) {
    const Key key{uint16_t(32768 + offset(rng)), uint16_t(32768 + offset(rng)), uint16_t(32768 + offset(rng) / 4)};
    for (int depth : {16, 15, 12, 8, 3, 1}) {
      const octomap::OcTreeNode* expected = reference_->search(octomap::OcTreeKey(key.x, key.y, key.z), depth);
      const auto hit = tree_->search(key, depth);
      ASSERT_EQ(hit.has_value(), expected != nullptr);
      if (hit) EXPECT_EQ(hit->log_odds, expected->getLogOdds());
    }
  }
}

TEST_F(OctreeApiTest, LeavesWithDepthMatchOctoMapIterator) {
  std::map<std::tuple<int, int, int, int>, float> expected;
  for (auto it = reference_->begin_leafs(); it != reference_->end_leafs(); ++it) {
    const auto k = it.getKey();
    expected[{k[0], k[1], k[2], int(it.getDepth())}] = it->getLogOdds();
  }
  std::size_t seen = 0;
  tree_->for_each_leaf([&](const Leaf& leaf) {
    const auto found = expected.find({leaf.key.x, leaf.key.y, leaf.key.z, leaf.depth});
    ASSERT_NE(found, expected.end());
    EXPECT_EQ(found->second, leaf.log_odds);
    ++seen;
  });
  EXPECT_EQ(seen, expected.size());
}

TEST_F(OctreeApiTest, MetricBoundsMatchOctoMap) {
  double x0, y0, z0, x1, y1, z1;
  reference_->getMetricMin(x0, y0, z0);
  reference_->getMetricMax(x1, y1, z1);
  const auto bounds = tree_->metric_bounds();
  ASSERT_TRUE(bounds.has_value());
  EXPECT_NEAR(bounds->min_m.x(), x0, 1e-6);
  EXPECT_NEAR(bounds->min_m.y(), y0, 1e-6);
  EXPECT_NEAR(bounds->min_m.z(), z0, 1e-6);
  EXPECT_NEAR(bounds->max_m.x(), x1, 1e-6);
  EXPECT_NEAR(bounds->max_m.y(), y1, 1e-6);
  EXPECT_NEAR(bounds->max_m.z(), z1, 1e-6);
}

TEST_F(OctreeApiTest, ConversionToAndFromOctoMapIsLossless) {
  const Octree from = Octree::from_octomap(*reference_);
  EXPECT_TRUE(from == *tree_);
  const auto back = tree_->to_octomap();
  EXPECT_EQ(test::octomap_ot_bytes(*back), test::octomap_ot_bytes(*reference_));
  EXPECT_EQ(back->getProbHitLog(), reference_->getProbHitLog());
  EXPECT_EQ(back->getClampingThresMaxLog(), reference_->getClampingThresMaxLog());
}

TEST_F(OctreeApiTest, ExpandPruneAndMaxLikelihoodMatchOctoMap) {
  octomap::OcTree reference(*reference_);
  Octree tree = *tree_;
  reference.expand();
  tree.expand();
  EXPECT_EQ(tree.node_count(), reference.size());
  EXPECT_EQ(test::octomap_ot_bytes(*tree.to_octomap()), test::octomap_ot_bytes(reference));
  reference.toMaxLikelihood();
  reference.prune();
  tree.to_max_likelihood();
  tree.prune();
  EXPECT_EQ(test::octomap_ot_bytes(*tree.to_octomap()), test::octomap_ot_bytes(reference));
}

TEST_F(OctreeApiTest, UsesLessThanHalfOfOctoMapsMemory) {
  // OcTree::memoryUsage() counts its nodes and child arrays without malloc overhead.
  EXPECT_LT(static_cast<double>(tree_->memory_bytes()), 0.5 * static_cast<double>(reference_->memoryUsage()));
}

}  // namespace
}  // namespace octoray
