// SPDX-License-Identifier: BSD-3-Clause
// Stage 3 against liboctomap's updateNode on scans whose updates crowd under one child of
// the root: merged on 1 thread (one walk per root child) and on 2 and 5 (the crowded child
// split into walks below it, sharing its arena), the trees, their bytes and the changed
// keys are OctoMap's. Coarse blocks of voxels share their history, so leaves clamp, prune
// into large leaves, meet updates at their bound and get expanded again.
#include "support/octomap_oracle.hpp"

#include "core/octree_update.hpp"

#include <octoray/octree.hpp>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace octoray {
namespace {

/// One scan's updates: an 84^3-voxel cube around the corner shared by the 8 depth-2
/// children of one root child (42^3 voxels each: more than one walk holds), hit or missed
/// by 16^3 blocks (depth-12 nodes): some always hit, some always missed (they reach their
/// bound by scan 5), some in turn. The cube's faces cut depth-14 nodes, so depth-15 leaves
/// are pruned there. Plus a few voxels under three other root children.
std::vector<detail::VoxelUpdate> scan_updates(int scan) {
  constexpr int kCorner = 49152;  // 32768 + 16384: a depth-2 boundary in every axis
  constexpr int kHalf = 42;
  std::vector<detail::VoxelUpdate> updates;
  for (int x = kCorner - kHalf; x < kCorner + kHalf; ++x)
    for (int y = kCorner - kHalf; y < kCorner + kHalf; ++y)
      for (int z = kCorner - kHalf; z < kCorner + kHalf; ++z) {
        // Scan 3 leaves one block out: its pruned leaf is not walked at all.
        const int block = (x >> 4) * 7 + (y >> 4) * 3 + (z >> 4);
        if (scan == 3 && block % 11 == 0) continue;
        const int kind = block % 3;
        const bool hit = kind == 0 || (kind == 2 && scan % 2 == 0);
        updates.push_back(detail::make_update(Key{uint16_t(x), uint16_t(y), uint16_t(z)}, hit));
      }
  for (int i = 0; i < 50; ++i) {
    const auto k = static_cast<uint16_t>(1000 + 37 * i + scan);
    updates.push_back(detail::make_update(Key{k, uint16_t(40000 + i), k}, i % 2 == 0));
    updates.push_back(detail::make_update(Key{uint16_t(60000 - i), k, k}, scan % 2 == 0));
    updates.push_back(detail::make_update(Key{k, k, uint16_t(33000 + 3 * i)}, true));
  }
  std::sort(updates.begin(), updates.end());
  return updates;
}

struct Merged {
  std::string ot_bytes;
  std::vector<KeyChange> changes;
};

Merged octomap_merge(const std::vector<std::vector<detail::VoxelUpdate>>& scans, bool lazy_eval) {
  const auto tree = test::make_octomap_tree(MapConfig{});
  tree->enableChangeDetection(true);
  for (const auto& updates : scans)
    for (detail::VoxelUpdate u : updates) {
      const Key key = key_from_morton(u >> 1);
      tree->updateNode(octomap::OcTreeKey(key.x, key.y, key.z), (u & 1) != 0, lazy_eval);
    }
  if (lazy_eval) tree->updateInnerOccupancy();
  Merged merged{test::octomap_ot_bytes(*tree), {}};
  for (auto it = tree->changedKeysBegin(); it != tree->changedKeysEnd(); ++it)
    merged.changes.push_back(KeyChange{Key{it->first[0], it->first[1], it->first[2]}, it->second});
  std::sort(merged.changes.begin(), merged.changes.end(),
            [](const KeyChange& a, const KeyChange& b) { return morton_code(a.key) < morton_code(b.key); });
  return merged;
}

Merged octoray_merge(const std::vector<std::vector<detail::VoxelUpdate>>& scans, bool lazy_eval, int threads) {
  const MapConfig config;
  Octree tree(config.resolution_m, to_log_odds(config));
  tree.enable_change_detection(true);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    for (const auto& updates : scans) detail::apply_updates(tree, updates, true, lazy_eval);
  });
  if (lazy_eval) tree.update_inner_occupancy();
  return Merged{test::octomap_ot_bytes(*tree.to_octomap()), tree.changed_keys()};
}

void expect_same_changes(const std::vector<KeyChange>& actual, const std::vector<KeyChange>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ASSERT_EQ(actual[i].key, expected[i].key) << i;
    ASSERT_EQ(actual[i].created, expected[i].created) << i;
  }
}

class MergeSplitTest : public ::testing::TestWithParam<bool> {};

TEST_P(MergeSplitTest, SplitWalksMergeAsOctoMap) {
  const bool lazy_eval = GetParam();
  std::vector<std::vector<detail::VoxelUpdate>> scans;
  for (int scan = 0; scan < 6; ++scan) scans.push_back(scan_updates(scan));
  const Merged expected = octomap_merge(scans, lazy_eval);
  for (int threads : {1, 2, 5}) {
    SCOPED_TRACE(threads);
    const Merged merged = octoray_merge(scans, lazy_eval, threads);
    EXPECT_TRUE(merged.ot_bytes == expected.ot_bytes);
    expect_same_changes(merged.changes, expected.changes);
  }
}

INSTANTIATE_TEST_SUITE_P(LazyEval, MergeSplitTest, ::testing::Bool(),
                         [](const auto& info) { return info.param ? std::string("Lazy") : std::string("Pruned"); });

}  // namespace
}  // namespace octoray
