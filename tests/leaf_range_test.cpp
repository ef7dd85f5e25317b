// SPDX-License-Identifier: BSD-3-Clause
// Leaf ranges against liboctomap's begin_leafs / begin_leafs_bbx on the same tree: the
// same leaves in the same order, with the same key, depth, centre, size and log-odds.
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <iterator>

namespace octoray {
namespace {

static_assert(std::forward_iterator<LeafIterator>);

struct Seen {
  Key key;
  int depth;
  double x, y, z, size;
  float log_odds;
  bool operator==(const Seen& o) const {
    return key == o.key && depth == o.depth && std::memcmp(&x, &o.x, 4 * sizeof(double)) == 0 &&
           std::memcmp(&log_odds, &o.log_odds, sizeof(float)) == 0;
  }
};

std::vector<Seen> seen(const LeafRange& range) {
  std::vector<Seen> leaves;
  for (const LeafView& leaf : range)
    leaves.push_back(Seen{leaf.key, leaf.depth, leaf.center_m.x(), leaf.center_m.y(), leaf.center_m.z(), leaf.size_m,
                          leaf.log_odds});
  return leaves;
}

template <class Iterator>
std::vector<Seen> seen(Iterator it, const Iterator& end) {
  std::vector<Seen> leaves;
  for (; it != end; ++it) {
    const auto& k = it.getKey();
    leaves.push_back(Seen{Key{k[0], k[1], k[2]}, int(it.getDepth()), it.getX(), it.getY(), it.getZ(), it.getSize(),
                          it->getLogOdds()});
  }
  return leaves;
}

octomap::OcTreeKey to_octomap_key(const Key& key) { return octomap::OcTreeKey(key.x, key.y, key.z); }

void expect_same_leaves(const std::vector<Seen>& got, const std::vector<Seen>& expected, const std::string& what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_TRUE(got[i] == expected[i]) << what << ": leaf " << i << " key " << got[i].key.x << "," << got[i].key.y << ","
                                       << got[i].key.z << " depth " << got[i].depth << " vs key " << expected[i].key.x
                                       << "," << expected[i].key.y << "," << expected[i].key.z << " depth "
                                       << expected[i].depth;
}

TEST(LeafRange, WholeTreeAtEveryDepthAsBeginLeafs) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  for (const int depth : {0, 16, 15, 11, 6, 1}) {
    const auto expected = seen(reference.begin_leafs(depth), reference.end_leafs());
    expect_same_leaves(seen(tree.leaves(depth)), expected, "depth " + std::to_string(depth));
  }
  EXPECT_EQ(seen(tree.leaves()).size(), tree.leaf_count());
}

TEST(LeafRange, KeyBoxesAsBeginLeafsBbx) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  const Key o = *tree.coord_to_key(test::ouster_scans()[0].origin_world.cast<double>());
  const auto shifted = [](const Key& k, int dx, int dy, int dz) {
    return Key{uint16_t(k.x + dx), uint16_t(k.y + dy), uint16_t(k.z + dz)};
  };
  // Corners on node borders (multiples of 16 and 64 keys) catch OctoMap's overlap test,
  // which also keeps a node whose upper face touches box.min.
  const Key aligned{uint16_t(o.x & ~63), uint16_t(o.y & ~15), uint16_t(o.z & ~15)};
  const std::vector<KeyBox> boxes = {
      KeyBox{},
      KeyBox{shifted(o, -25, -25, -5), shifted(o, 25, 25, 5)},
      KeyBox{aligned, shifted(aligned, 64, 32, 16)},
      KeyBox{shifted(aligned, -1, -1, -1), shifted(aligned, 63, 15, 15)},
      KeyBox{shifted(o, 0, -100, -20), shifted(o, 0, 100, 20)},  // one key thick
      KeyBox{shifted(o, 10, 0, 0), shifted(o, -10, 5, 5)},        // min > max in x
      KeyBox{shifted(o, 400, 400, 400), shifted(o, 500, 500, 500)},
  };
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    for (const int depth : {0, 16, 14, 9, 3}) {
      const auto expected = seen(
          reference.begin_leafs_bbx(to_octomap_key(boxes[b].min), to_octomap_key(boxes[b].max), depth),
          reference.end_leafs_bbx());
      expect_same_leaves(seen(tree.leaves_in(boxes[b], depth)), expected,
                         "box " + std::to_string(b) + " depth " + std::to_string(depth));
      if (b == 1 && depth == 0) EXPECT_GT(expected.size(), 1000u);
    }
  }
}

TEST(LeafRange, MetricBoxesAsBeginLeafsBbx) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  const Eigen::Vector3f o = test::ouster_scans()[1].origin_world;
  const std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> boxes = {
      {o - Eigen::Vector3f(6, 6, 2), o + Eigen::Vector3f(6, 6, 2)},
      {Eigen::Vector3f(0.2f, 0.4f, -0.2f), Eigen::Vector3f(3.2f, 4.0f, 1.0f)},  // corners on voxel borders
  };
  std::size_t total = 0;
  for (const auto& [min_m, max_m] : boxes) {
    for (const int depth : {0, 13}) {
      const auto expected =
          seen(reference.begin_leafs_bbx(test::to_point3d(min_m), test::to_point3d(max_m), depth), reference.end_leafs_bbx());
      expect_same_leaves(seen(tree.leaves_in(min_m.cast<double>(), max_m.cast<double>(), depth)), expected, "metric box");
      total += expected.size();
    }
  }
  EXPECT_GT(total, 1000u);
}

TEST(LeafRange, MetricBoxOutsideTheKeyRangeIsEmpty) {
  // OctoMap's iterator is broken there (it keeps the root on its stack with no tree, and
  // dereferencing it crashes); octoray gives an empty range.
  const Octree& tree = test::ouster_tree();
  EXPECT_EQ(tree.leaves_in(Eigen::Vector3d(-1e5, 0, 0), Eigen::Vector3d(1, 1, 1)).begin(), LeafIterator());
  EXPECT_EQ(tree.leaves_in(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, std::nan(""), 1)).begin(), LeafIterator());
  EXPECT_NE(tree.leaves_in(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)).begin(), LeafIterator());
}

TEST(LeafRange, ATreeThatIsOneLeaf) {
  const Octree& map = test::ouster_tree();
  bool given = false;
  const Octree one = Octree::from_preorder(map.resolution_m(), map.params(), [&] {
    given = true;
    return PreorderNode{1.25f, 0};
  });
  ASSERT_TRUE(given);
  const auto reference = one.to_octomap();
  const KeyBox far{Key{100, 100, 100}, Key{200, 200, 200}};
  const auto expected = seen(reference->begin_leafs_bbx(to_octomap_key(far.min), to_octomap_key(far.max)),
                             reference->end_leafs_bbx());
  ASSERT_EQ(expected.size(), 1u);  // OctoMap never tests the root against the box
  expect_same_leaves(seen(one.leaves_in(far)), expected, "root leaf");
  EXPECT_TRUE(seen(Octree(0.2, map.params()).leaves()).empty());
}

TEST(LeafRange, ForwardIteratorIsMultiPass) {
  const LeafRange range = test::ouster_tree().leaves(12);
  LeafIterator a = range.begin();
  LeafIterator b = a;
  ++a;
  ++a;
  b++;
  ++b;
  EXPECT_TRUE(a == b);
  EXPECT_EQ(a->key, (*b).key);
  EXPECT_EQ(std::distance(range.begin(), range.end()), static_cast<std::ptrdiff_t>(seen(range).size()));
  EXPECT_THROW(test::ouster_tree().leaves(17), std::invalid_argument);
}

}  // namespace
}  // namespace octoray
