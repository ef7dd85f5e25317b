// SPDX-License-Identifier: BSD-3-Clause
// Octree::to_octomap and Octree::from_octomap against the trees OctoMap builds itself:
// its .ot reader is the reference for to_octomap (same nodes, node count and bytes), and
// from_octomap must copy every value as it is, whether or not it follows OctoMap's rules.
#include "core/arena_fill.hpp"
#include "support/octomap_oracle.hpp"

#include <octoray/mapper.hpp>
#include <octoray/octree.hpp>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <random>
#include <sstream>
#include <tuple>
#include <vector>

namespace octoray {
namespace {

// OctoMap building a tree from pre-order nodes (.ot node data) with its own reader.
std::unique_ptr<octomap::OcTree> octomap_from_nodes(double resolution_m, const std::vector<PreorderNode>& nodes) {
  std::stringstream data;
  for (const PreorderNode& n : nodes) {
    data.write(reinterpret_cast<const char*>(&n.log_odds), sizeof(float));
    data.put(static_cast<char>(n.child_mask));
  }
  auto tree = std::make_unique<octomap::OcTree>(resolution_m);
  tree->readData(data);
  return tree;
}

std::unique_ptr<octomap::OcTree> read_by_octomap(const Octree& tree) {
  std::vector<PreorderNode> nodes;
  tree.for_each_node_preorder([&](const PreorderNode& n) { nodes.push_back(n); });
  return octomap_from_nodes(tree.resolution_m(), nodes);
}

void expect_round_trip(const Octree& tree) {
  const std::unique_ptr<octomap::OcTree> reference = read_by_octomap(tree);
  ASSERT_NE(reference, nullptr);
  const std::unique_ptr<octomap::OcTree> converted = tree.to_octomap();
  EXPECT_TRUE(*converted == *reference);  // node count, resolution and every node's value
  EXPECT_EQ(converted->size(), reference->size());
  EXPECT_EQ(converted->getNumLeafNodes(), reference->getNumLeafNodes());
  EXPECT_EQ(test::octomap_ot_bytes(*converted), test::octomap_ot_bytes(*reference));
  EXPECT_EQ(converted->getProbHitLog(), tree.params().hit);
  EXPECT_EQ(converted->getProbMissLog(), tree.params().miss);
  EXPECT_EQ(converted->getClampingThresMinLog(), tree.params().clamp_min);
  EXPECT_EQ(converted->getClampingThresMaxLog(), tree.params().clamp_max);
  EXPECT_EQ(converted->getOccupancyThresLog(), tree.params().occupied);

  const Octree back = Octree::from_octomap(*reference);
  EXPECT_TRUE(back == tree);
  EXPECT_EQ(back.node_count(), tree.node_count());
  EXPECT_EQ(Octree::from_octomap(*converted).params(), tree.params());
}

class OctomapBridgeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_.resolution_m = 0.2;
    config_.max_range_m = 30.0;
    Mapper mapper(config_, MapperOptions{Backend::tbb, 2});
    for (const Scan& scan : test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph"))
      mapper.insert(scan);
    ouster_ = std::make_unique<Octree>(mapper.tree());
  }
  static inline MapConfig config_;
  static inline std::unique_ptr<Octree> ouster_;
};

TEST_F(OctomapBridgeTest, PrunedOusterMapRoundTrips) {
  ASSERT_GT(ouster_->node_count(), 500'000u);
  expect_round_trip(*ouster_);
}

TEST_F(OctomapBridgeTest, UnprunedTreeRoundTrips) {
  // OctoMap's expandNode on every pruned leaf above the finest level: 8 equal leaf
  // children each, which prune() would collapse again.
  const std::unique_ptr<octomap::OcTree> expanded = ouster_->to_octomap();
  std::vector<std::pair<octomap::OcTreeKey, unsigned>> pruned_leaves;
  for (auto it = expanded->begin_leafs(); it != expanded->end_leafs(); ++it)
    if (it.getDepth() < expanded->getTreeDepth()) pruned_leaves.emplace_back(it.getKey(), it.getDepth());
  ASSERT_GT(pruned_leaves.size(), 1000u);
  for (const auto& [key, depth] : pruned_leaves) expanded->expandNode(expanded->search(key, depth));
  const Octree tree = Octree::from_octomap(*expanded);
  EXPECT_EQ(tree.node_count(), expanded->size());
  EXPECT_EQ(test::octomap_ot_bytes(*tree.to_octomap()), test::octomap_ot_bytes(*expanded));
  expect_round_trip(tree);
  Octree pruned = tree;
  pruned.prune();
  EXPECT_TRUE(pruned == *ouster_);
}

TEST_F(OctomapBridgeTest, NonDefaultParametersRoundTrip) {
  MapConfig config = config_;
  config.prob_hit = 0.8;
  config.prob_miss = 0.3;
  config.clamp_min = 0.2;
  config.clamp_max = 0.9;
  config.occupancy_threshold = 0.6;
  config.resolution_m = 0.35;
  Mapper mapper(config, MapperOptions{Backend::serial, 0});
  mapper.insert(test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph").front());
  expect_round_trip(mapper.tree());
  const std::unique_ptr<octomap::OcTree> converted = mapper.tree().to_octomap();
  EXPECT_EQ(converted->getResolution(), 0.35);
  EXPECT_FLOAT_EQ(converted->getProbHit(), 0.8f);
  EXPECT_FLOAT_EQ(converted->getOccupancyThres(), 0.6f);
}

TEST_F(OctomapBridgeTest, ValuesAreCopiedAsTheyAreNotRecomputed) {
  // An OctoMap file whose inner nodes do not hold the max of their children (and leaves
  // outside the clamping range): from_octomap keeps every value, and to_octomap too.
  const std::unique_ptr<octomap::OcTree> source = ouster_->to_octomap();
  int n = 0;
  for (auto it = source->begin_tree(); it != source->end_tree(); ++it, ++n) {
    const float value = it->getLogOdds();
    it->setLogOdds(source->nodeHasChildren(&*it) ? -value - 7.0f : (n % 97 == 0 ? 11.5f : value));
  }
  std::stringstream file;
  source->write(file);
  const std::string file_bytes = file.str();
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(file));
  const auto* read_tree = dynamic_cast<const octomap::OcTree*>(read.get());
  ASSERT_NE(read_tree, nullptr);

  const Octree tree = Octree::from_octomap(*read_tree);
  const NodeRef root = *tree.root();
  EXPECT_EQ(tree.log_odds(root), -ouster_->log_odds(*ouster_->root()) - 7.0f);
  EXPECT_EQ(test::octomap_ot_bytes(*tree.to_octomap()), file_bytes);
  EXPECT_FALSE(tree == *ouster_);
  Octree recomputed = tree;
  recomputed.update_inner_occupancy();
  EXPECT_FALSE(recomputed == tree);
}

Octree from_octomap_on(int threads, const octomap::OcTree& source) {
  Octree tree(source.getResolution(), LogOddsParams{});
  tbb::task_arena(threads).execute([&] { tree = Octree::from_octomap(source); });
  return tree;
}

// Blocks of a thread's last run that it did not use: free, so a copy is at most this much
// larger than one made by a single thread.
std::size_t unused_run_bytes(int threads) {
  return std::size_t(threads) * 8 * detail::ArenaFill::kSegmentBlocks * (8 * sizeof(float) * 2 + 1);
}

TEST_F(OctomapBridgeTest, ThreadsSharingASubtreeCopyAsOneThreadDoes) {
  const std::unique_ptr<octomap::OcTree> source = read_by_octomap(*ouster_);
  const Octree one = from_octomap_on(1, *source);
  const Octree eight = from_octomap_on(8, *source);  // more threads than the 8 subtrees
  EXPECT_TRUE(one == *ouster_);
  EXPECT_TRUE(eight == *ouster_);
  EXPECT_EQ(eight.node_count(), ouster_->node_count());
  EXPECT_EQ(eight.leaf_count(), ouster_->leaf_count());  // the unused blocks are free blocks
  EXPECT_LE(eight.memory_bytes(), one.memory_bytes() + unused_run_bytes(8));
  // Growing the copies (the free blocks first) keeps them equal to OctoMap's expanded tree.
  Octree expanded = eight;
  expanded.expand();
  const std::unique_ptr<octomap::OcTree> reference = ouster_->to_octomap();
  reference->expand();
  EXPECT_EQ(test::octomap_ot_bytes(*expanded.to_octomap()), test::octomap_ot_bytes(*reference));
}

TEST(OctomapBridge, TreeBelowOneChildOfTheRootCopiesOnManyThreads) {
  // Every point in one octant: the root has one child and the tree is a chain of single
  // children down to where it branches, so all copy tasks fill one arena. Half the updates
  // are lazy, leaving inner nodes that do not hold the max of their children.
  octomap::OcTree source(0.1);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate_m(20.0, 26.0);
  for (int i = 0; i < 100'000; ++i)
    source.updateNode(octomap::point3d(coordinate_m(random), coordinate_m(random), coordinate_m(random) / 4),
                      i % 3 != 0, /*lazy_eval=*/i % 2 == 0);
  int root_children = 0;
  for (unsigned i = 0; i < 8; ++i) root_children += source.nodeChildExists(source.getRoot(), i) ? 1 : 0;
  ASSERT_EQ(root_children, 1);
  ASSERT_GT(source.size(), 50'000u);  // 0.4 m cells: about 900 nodes, the copy runs in tasks
  const Octree one = from_octomap_on(1, source);
  for (int threads : {2, 5}) {
    const Octree copy = from_octomap_on(threads, source);
    EXPECT_EQ(copy.node_count(), source.size());
    EXPECT_EQ(copy.leaf_count(), source.getNumLeafNodes());
    EXPECT_EQ(test::octomap_ot_bytes(*copy.to_octomap()), test::octomap_ot_bytes(source));
    EXPECT_TRUE(copy == one);
    EXPECT_LE(copy.memory_bytes(), one.memory_bytes() + unused_run_bytes(threads));
  }
}

TEST(OctomapBridge, SmallTreeKeepsASmallChunk) {
  octomap::OcTree source(0.1);
  for (int i = 0; i < 20; ++i) source.updateNode(octomap::point3d(0.3 * i, -0.2 * i, 0.1 * i), true);
  const Octree copy = from_octomap_on(2, source);
  EXPECT_EQ(test::octomap_ot_bytes(*copy.to_octomap()), test::octomap_ot_bytes(source));
  // A chunk reserved whole (2 MiB) for each of the 8 subtrees while copying, then fitted.
  EXPECT_LT(copy.memory_bytes(), 256u << 10);
}

TEST(OctomapBridge, EmptyAndRootOnlyTrees) {
  const Octree empty(0.1, to_log_odds(MapConfig{}));
  const std::unique_ptr<octomap::OcTree> converted = empty.to_octomap();
  EXPECT_EQ(converted->getRoot(), nullptr);
  EXPECT_EQ(converted->size(), 0u);
  EXPECT_TRUE(Octree::from_octomap(*converted).empty());

  const std::unique_ptr<octomap::OcTree> root_only = octomap_from_nodes(0.1, {PreorderNode{1.25f, 0}});
  const Octree tree = Octree::from_octomap(*root_only);
  EXPECT_EQ(tree.node_count(), 1u);
  EXPECT_FALSE(tree.has_children(*tree.root()));
  EXPECT_EQ(test::octomap_ot_bytes(*tree.to_octomap()), test::octomap_ot_bytes(*root_only));
  EXPECT_EQ(tree.to_octomap()->size(), 1u);
}

}  // namespace
}  // namespace octoray
