// SPDX-License-Identifier: BSD-3-Clause
// Key/coordinate conversions, update_node and insert_ray against liboctomap's
// coordToKey/keyToCoord, updateNode and insertRay, on copies of one tree.
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace octoray {
namespace {

Key to_key(const octomap::OcTreeKey& key) { return Key{key[0], key[1], key[2]}; }
octomap::OcTreeKey to_octomap_key(const Key& key) { return octomap::OcTreeKey(key.x, key.y, key.z); }

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

TEST(Conversions, KeysAndCoordinatesAtEveryDepth) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-7000.0, 7000.0);
  std::vector<double> values = {0.0, -0.0, 0.1, -0.1, 0.2, -0.2, 6553.4, 6553.6, -6553.6, -6553.61, 1e12, std::nan("")};
  for (int i = 0; i < 300; ++i) values.push_back(coord(rng));
  for (int i = 0; i < 300; ++i) values.push_back(coord(rng) * 1e-3);
  for (std::size_t i = 0; i + 2 < values.size(); ++i) {
    const Eigen::Vector3d p(values[i], values[i + 1], values[(i * 7) % values.size()]);
    for (int depth = 0; depth <= kTreeDepth; ++depth) {
      octomap::OcTreeKey expected;
      const bool valid = reference.coordToKeyChecked(p.x(), p.y(), p.z(), depth, expected);
      const auto key = tree.coord_to_key(p, depth);
      ASSERT_EQ(key.has_value(), valid) << p.transpose() << " depth " << depth;
      if (!valid) continue;
      ASSERT_EQ(*key, to_key(expected)) << p.transpose() << " depth " << depth;
      const auto finest = *tree.coord_to_key(p);
      ASSERT_EQ(Octree::adjust_key_at_depth(finest, depth), to_key(reference.adjustKeyAtDepth(to_octomap_key(finest), depth)));
      const Eigen::Vector3d centre = tree.key_to_coord(finest, depth);
      for (int axis = 0; axis < 3; ++axis)
        ASSERT_TRUE(same_double(centre[axis], reference.keyToCoord(finest[axis], depth))) << depth;
    }
    const auto key = tree.coord_to_key(p);
    if (!key) continue;
    const Eigen::Vector3d centre = tree.key_to_coord(*key);
    for (int axis = 0; axis < 3; ++axis) ASSERT_TRUE(same_double(centre[axis], reference.keyToCoord((*key)[axis])));
  }
  for (int depth = 0; depth <= kTreeDepth; ++depth)
    EXPECT_TRUE(same_double(tree.node_size_m(depth), reference.getNodeSize(depth)));
  EXPECT_THROW(tree.node_size_m(17), std::invalid_argument);
}

TEST(Conversions, ProbabilityAndOccupancyAtPoints) {
  for (const double l : {-5.0, -2.0, -0.4054651, 0.0, 0.3, 0.8472979, 3.5, 40.0}) {
    EXPECT_TRUE(same_double(probability(l), octomap::probability(l))) << l;
    EXPECT_EQ(logodds(probability(l)), octomap::logodds(octomap::probability(l)));
  }
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  std::size_t known = 0;
  for (const Ray& ray : test::hostile_rays(0.2, 2000)) {
    const Eigen::Vector3d p = (ray.origin_m + ray.direction).cast<double>();
    if (!std::isfinite(p.sum())) continue;
    const octomap::OcTreeNode* node = reference.search(p.x(), p.y(), p.z());
    const auto occupancy = tree.occupancy(p);
    ASSERT_EQ(occupancy.has_value(), node != nullptr) << p.transpose();
    if (node) ASSERT_TRUE(same_double(*occupancy, node->getOccupancy()));
    known += node != nullptr;
  }
  EXPECT_GT(known, 100u);
}

/// Depth of the node `node` that reference.search(key) finds.
int octomap_depth(const octomap::OcTree& reference, const octomap::OcTreeKey& key, const octomap::OcTreeNode* node) {
  for (int depth = 1; depth <= kTreeDepth; ++depth)
    if (reference.search(key, depth) == node) return depth;
  return 0;
}

class NodeUpdateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tree_ = std::make_unique<Octree>(test::ouster_tree());
    reference_ = std::make_unique<octomap::OcTree>(test::ouster_octomap());
  }
  void expect_same_trees() {
    ASSERT_EQ(tree_->node_count(), reference_->size());
    ASSERT_TRUE(*tree_ == Octree::from_octomap(*reference_));
  }
  /// Keys where updates change something: leaves of the map, their neighbours, new space.
  std::vector<Key> update_keys(std::size_t count) {
    std::vector<Key> leaves;
    for (const LeafView& leaf : tree_->leaves()) leaves.push_back(leaf.key);
    std::mt19937 rng(5);
    std::vector<Key> keys;
    for (std::size_t i = 0; i < count; ++i) {
      Key key = leaves[rng() % leaves.size()];
      if (i % 3 == 1) key.x = static_cast<uint16_t>(key.x + int(rng() % 5) - 2);
      if (i % 5 == 2) key.z = static_cast<uint16_t>(key.z + 40 + rng() % 20);  // unknown space
      keys.push_back(key);
    }
    return keys;
  }
  std::unique_ptr<Octree> tree_;
  std::unique_ptr<octomap::OcTree> reference_;
};

TEST_F(NodeUpdateTest, UpdateNodeAsOctoMap) {
  const std::vector<float> deltas = {0.0f, 1e-3f, -0.4054651f, 0.8472979f, 3.0f, -5.0f};
  std::mt19937 rng(9);
  std::size_t pruned_returns = 0;
  const auto keys = update_keys(40000);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const bool lazy = i % 7 == 3;
    const octomap::OcTreeKey key = to_octomap_key(keys[i]);
    NodeHit got;
    const octomap::OcTreeNode* expected;
    switch (rng() % 4) {
      case 0: {
        const bool occupied = rng() % 2;
        got = tree_->update_node(keys[i], occupied, lazy);
        expected = reference_->updateNode(key, occupied, lazy);
        break;
      }
      case 1: {
        const float delta = deltas[rng() % deltas.size()];
        got = tree_->update_node(keys[i], delta, lazy);
        expected = reference_->updateNode(key, delta, lazy);
        break;
      }
      default: {  // by point: the voxel's centre, or a point inside it
        const Eigen::Vector3d p = tree_->key_to_coord(keys[i]) + Eigen::Vector3d(0.09, -0.03, 0.0);
        const bool occupied = rng() % 2;
        got = *tree_->update_node(p, occupied, lazy);
        expected = reference_->updateNode(p.x(), p.y(), p.z(), occupied, lazy);
      }
    }
    ASSERT_EQ(got.log_odds, expected->getLogOdds()) << i;
    ASSERT_EQ(got.depth, octomap_depth(*reference_, key, expected)) << i;
    pruned_returns += got.depth < kTreeDepth;
  }
  EXPECT_GT(pruned_returns, 0u);
  expect_same_trees();
  tree_->update_inner_occupancy();
  reference_->updateInnerOccupancy();
  expect_same_trees();
  EXPECT_FALSE(tree_->update_node(Eigen::Vector3d(1e9, 0, 0), true).has_value());
}

TEST_F(NodeUpdateTest, LazyLeavesInnerNodesUntouched) {
  const auto before = *tree_;
  for (const Key& key : update_keys(5000)) {
    tree_->update_node(key, true, true);
    reference_->updateNode(to_octomap_key(key), true, true);
  }
  expect_same_trees();
  EXPECT_EQ(tree_->log_odds(*tree_->root()), before.log_odds(*before.root()));
  tree_->update_inner_occupancy();
  reference_->updateInnerOccupancy();
  expect_same_trees();
}

TEST_F(NodeUpdateTest, FromAnEmptyTree) {
  tree_ = std::make_unique<Octree>(0.2, test::ouster_tree().params());
  reference_ = test::make_octomap_tree(test::ouster_config());
  for (int i = 0; i < 3000; ++i) {
    const Key key{uint16_t(32768 + i % 16), uint16_t(32760 + (i / 16) % 16), uint16_t(32768 - i / 256)};
    tree_->update_node(key, i % 5 != 0, false);
    reference_->updateNode(to_octomap_key(key), i % 5 != 0, false);
  }
  expect_same_trees();
}

TEST_F(NodeUpdateTest, InsertRayAsOctoMap) {
  std::size_t refused = 0;
  int n = 0;
  for (const Scan& scan : test::ouster_scans()) {
    for (std::size_t i = 0; i < scan.points_world.size(); i += 71, ++n) {
      const double max_range_m = std::array{-1.0, 0.0, 10.0, 30.0}[n % 4];
      const bool lazy = n % 9 == 4;
      Eigen::Vector3f end = scan.points_world[i];
      if (n % 50 == 7) end.x() = 1e5f;  // out of the key range: refused, nothing changes
      const bool expected =
          reference_->insertRay(test::to_point3d(scan.origin_world), test::to_point3d(end), max_range_m, lazy);
      ASSERT_EQ(tree_->insert_ray(scan.origin_world, end, max_range_m, lazy), expected) << n;
      refused += !expected;
    }
  }
  EXPECT_GT(refused, 0u);
  expect_same_trees();
}

}  // namespace
}  // namespace octoray
