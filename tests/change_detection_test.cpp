// SPDX-License-Identifier: BSD-3-Clause
// Change detection: the keys and values OcTree::changedKeys() holds, after single updates,
// rays, and whole scans merged by a Mapper on every backend.
#include "support/backend_test.hpp"
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace octoray {
namespace {

std::vector<KeyChange> octomap_changes(const octomap::OcTree& tree) {
  std::vector<KeyChange> changes;
  for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it)
    changes.push_back(KeyChange{Key{it->first[0], it->first[1], it->first[2]}, it->second});
  std::sort(changes.begin(), changes.end(),
            [](const KeyChange& a, const KeyChange& b) { return morton_code(a.key) < morton_code(b.key); });
  return changes;
}

std::size_t count_flips(const std::vector<KeyChange>& changes) {
  return std::count_if(changes.begin(), changes.end(), [](const KeyChange& c) { return !c.created; });
}

TEST(ChangeDetection, UpdatesAndRaysAsOctoMap) {
  Octree tree = test::ouster_tree();
  octomap::OcTree reference(test::ouster_octomap());
  EXPECT_FALSE(tree.change_detection_enabled());
  tree.enable_change_detection(true);
  reference.enableChangeDetection(true);
  EXPECT_TRUE(tree.change_detection_enabled());

  const Scan& scan = test::ouster_scans()[1];
  for (int round = 0; round < 3; ++round) {
    // Rays flip free voxels, hits and misses on one key flip it back (and remove it).
    for (std::size_t i = round; i < scan.points_world.size(); i += 97) {
      tree.insert_ray(scan.origin_world, scan.points_world[i], 20.0, round == 1);
      reference.insertRay(test::to_point3d(scan.origin_world), test::to_point3d(scan.points_world[i]), 20.0,
                          round == 1);
      const Eigen::Vector3d p = scan.points_world[i].cast<double>();
      for (const bool occupied : {false, false, true, true, true}) {
        tree.update_node(p, occupied);
        reference.updateNode(p.x(), p.y(), p.z(), occupied);
      }
    }
    const auto expected = octomap_changes(reference);
    ASSERT_EQ(tree.changed_keys(), expected) << "round " << round;
    EXPECT_EQ(tree.changed_key_count(), expected.size());
    EXPECT_GT(count_flips(expected), 0u);
    EXPECT_LT(count_flips(expected), expected.size());
    if (round == 1) {
      tree.reset_change_detection();
      reference.resetChangeDetection();
      EXPECT_EQ(tree.changed_key_count(), 0u);
    }
  }
  tree.enable_change_detection(false);
  const std::size_t before = tree.changed_key_count();
  tree.update_node(Eigen::Vector3d(40.0, 40.0, 40.0), true);
  EXPECT_EQ(tree.changed_key_count(), before);
}

/// Every 16th point of the Ouster scans: OctoMap's reference stays quick.
const std::vector<Scan>& thinned_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> thinned;
    for (const Scan& scan : test::ouster_scans()) {
      Scan& copy = thinned.emplace_back();
      copy.origin_world = scan.origin_world;
      for (std::size_t i = 0; i < scan.points_world.size(); i += 16) copy.points_world.push_back(scan.points_world[i]);
    }
    return thinned;
  }();
  return scans;
}

class MapperChangeDetectionTest : public test::BackendTest {
 protected:
  /// OctoMap's changed keys after scan 0, then (reset) after scan 1 and after scans 1-2,
  /// where a voxel flipped by scan 1 and back by scan 2 is gone again.
  static void SetUpTestSuite() {
    auto reference = test::make_octomap_tree(test::ouster_config());
    reference->enableChangeDetection(true);
    for (std::size_t k = 0; k < thinned_scans().size(); ++k) {
      test::octomap_insert(*reference, thinned_scans()[k], test::ouster_config().max_range_m);
      expected_.push_back(octomap_changes(*reference));
      if (k == 0) reference->resetChangeDetection();
    }
  }
  static inline std::vector<std::vector<KeyChange>> expected_;
};

TEST_P(MapperChangeDetectionTest, ScansMergedAsOctoMapReportsThem) {
  Mapper mapper(test::ouster_config(), MapperOptions{GetParam(), 0, -1});
  mapper.tree().enable_change_detection(true);
  for (std::size_t k = 0; k < thinned_scans().size(); ++k) {
    mapper.insert(thinned_scans()[k]);
    ASSERT_EQ(mapper.tree().changed_keys(), expected_[k]) << "after scan " << k;
    if (k == 0) mapper.tree().reset_change_detection();
  }
  EXPECT_GT(count_flips(expected_[1]), 0u);
  EXPECT_GT(count_flips(expected_[2]), 0u);
}

INSTANTIATE_TEST_SUITE_P(Backends, MapperChangeDetectionTest, ::testing::ValuesIn(all_backends()), test::backend_name);

}  // namespace
}  // namespace octoray
