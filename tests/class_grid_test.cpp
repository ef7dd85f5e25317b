// SPDX-License-Identifier: BSD-3-Clause
// The ClassGrid a large ray batch is cast on: each voxel's class is what the tree's
// search answers, and the batch's casts equal liboctomap's castRay.
#include "core/cast_lanes.hpp"
#include "core/class_grid.hpp"
#include "core/ray_lanes.hpp"
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <random>

namespace octoray {
namespace {

using detail::ClassGrid;
using detail::VoxelClass;

VoxelClass search_class(const Octree& tree, const Key& key) {
  const auto node = tree.search(key);
  if (!node) return VoxelClass::unknown;
  return node->log_odds >= tree.params().occupied ? VoxelClass::occupied : VoxelClass::free;
}

std::optional<ClassGrid> grid_of(const Octree& tree) {
  return ClassGrid::build(detail::OctreeAccess::storage(tree), tree.params().occupied, std::size_t{1} << 26);
}

TEST(ClassGrid, EachVoxelIsWhatSearchFinds) {
  const Octree& tree = test::ouster_tree();
  const auto grid = grid_of(tree);
  ASSERT_TRUE(grid.has_value());
  // Every leaf's corners and centre, and random keys in and around the map (unknown
  // space, the grid's edge and beyond).
  std::vector<Key> keys;
  for (const LeafView& leaf : tree.leaves()) {
    const int half = leaf.depth == kTreeDepth ? 0 : 1 << (kTreeDepth - leaf.depth - 1);
    for (const int dx : {-half, 0, half - 1})
      for (const int dz : {-half, half - 1})
        keys.push_back(Key{static_cast<uint16_t>(leaf.key.x + dx), leaf.key.y, static_cast<uint16_t>(leaf.key.z + dz)});
  }
  const auto bounds = tree.metric_bounds();
  ASSERT_TRUE(bounds.has_value());
  const Key low = *tree.coord_to_key(bounds->min_m), high = *tree.coord_to_key(bounds->max_m);
  std::mt19937 rng(5);
  for (int i = 0; i < 200000; ++i) {
    uint16_t key[3];
    for (int axis = 0; axis < 3; ++axis) {
      std::uniform_int_distribution<int> pick(low[axis] - 40, high[axis] + 40);
      key[axis] = static_cast<uint16_t>(pick(rng));
    }
    keys.push_back(Key{key[0], key[1], key[2]});
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const Key& key : keys) {
    const VoxelClass expected = search_class(tree, key);
    ASSERT_EQ(grid->at(key.x, key.y, key.z), expected) << key.x << "," << key.y << "," << key.z;
    ++counts[static_cast<int>(expected)];
  }
  EXPECT_GT(counts[0], 1000u);  // each class seen often
  EXPECT_GT(counts[1], 1000u);
  EXPECT_GT(counts[2], 1000u);
  EXPECT_EQ(grid->at(0, 0, 0), VoxelClass::unknown);
  EXPECT_EQ(grid->at(65535, 65535, 65535), VoxelClass::unknown);
}

TEST(ClassGrid, EmptyTreeAndVoxelsFarApart) {
  Octree tree(0.1, to_log_odds(MapConfig{}));
  const auto empty = grid_of(tree);
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->at(32768, 32768, 32768), VoxelClass::unknown);
  // Two voxels at opposite ends of the key range span a grid of 8192^3 bricks: refused.
  tree.update_node(Key{0, 0, 0}, true);
  tree.update_node(Key{65535, 65535, 65535}, true);
  EXPECT_FALSE(grid_of(tree).has_value());
}

TEST(ClassGrid, LargeBatchCastsAsOctoMap) {
  // More rays than the tree has nodes: RayCaster casts them on a grid.
  const Octree& tree = test::ouster_tree();
  const std::vector<Ray> distinct = test::hostile_rays(0.2, 30000);
  std::vector<Ray> rays;
  while (rays.size() < tree.node_count()) rays.insert(rays.end(), distinct.begin(), distinct.end());
  for (const bool ignore_unknown : {false, true}) {
    const double max_range_m = ignore_unknown ? 12.0 : 30.0;
    RayCaster caster(2);
    std::vector<RayHit> hits;
    caster.cast(tree, rays, ignore_unknown, max_range_m, hits);
    ASSERT_EQ(hits.size(), rays.size());
    for (std::size_t i = 0; i < distinct.size(); ++i)
      ASSERT_TRUE(test::same_hit(hits[i], test::octomap_cast(test::ouster_octomap(), rays[i], ignore_unknown, max_range_m)))
          << i;
    for (std::size_t i = distinct.size(); i < rays.size(); ++i)  // the rest repeat them
      ASSERT_TRUE(test::same_hit(hits[i], hits[i % distinct.size()])) << i;
  }
}

TEST(ClassGrid, LanesCastAsOneRayAtATime) {
  // The AVX2 lanes against the scalar walk on the same grid, with every way a walk ends:
  // occupied, unknown, max range (none, zero, short) and the key range's edge.
  if (!detail::ray_lanes_available()) GTEST_SKIP() << "this CPU has no AVX2";
  const Octree& tree = test::ouster_tree();
  const auto grid = grid_of(tree);
  ASSERT_TRUE(grid.has_value());
  const std::vector<Ray> rays = test::hostile_rays(0.2, 20000);
  for (const bool ignore_unknown : {false, true})
    for (const double max_range_m : {-1.0, 0.0, 4.0, 30.0}) {
      if (ignore_unknown && max_range_m <= 0.0) continue;  // each miss walks to the key range's edge
      const detail::CastQuery query{tree.resolution_m(), tree.params().occupied, ignore_unknown, max_range_m};
      std::vector<RayHit> lanes(rays.size()), one_by_one(rays.size());
      detail::cast_on_grid(*grid, query, rays, 0, rays.size(), lanes);
      detail::cast_on_grid_one_by_one(*grid, query, rays, 0, rays.size(), one_by_one);
      for (std::size_t i = 0; i < rays.size(); ++i)
        ASSERT_TRUE(test::same_hit(lanes[i], one_by_one[i])) << i << " ignore_unknown " << ignore_unknown << " max range " << max_range_m;
    }
}

TEST(ClassGrid, LanesWalkToTheKeyRangeEdge) {
  // A few voxels and rays that ignore unknown space without a max range: those that miss
  // walk to the edge of the key range, where castRay ends them.
  Octree tree(0.5, to_log_odds(MapConfig{}));
  tree.update_node(Eigen::Vector3d(3.2, 0.1, 0.1), true);
  tree.update_node(Eigen::Vector3d(0.1, -2.7, 0.3), false);
  const auto grid = grid_of(tree);
  ASSERT_TRUE(grid.has_value());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<Ray> rays = {Ray{Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(1, 0, 0)},
                           Ray{Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(-1, 0, 0)},
                           Ray{Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(0, 0, 1)},
                           Ray{Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(0, -1, -1)}};
  for (int i = 0; i < 9; ++i) rays.push_back(Ray{Eigen::Vector3f(unit(rng), unit(rng), unit(rng)), Eigen::Vector3f(unit(rng), unit(rng), unit(rng))});
  const auto reference = tree.to_octomap();
  const detail::CastQuery query{tree.resolution_m(), tree.params().occupied, true, -1.0};
  std::vector<RayHit> hits(rays.size());
  detail::cast_on_grid(*grid, query, rays, 0, rays.size(), hits);
  for (std::size_t i = 0; i < rays.size(); ++i)
    ASSERT_TRUE(test::same_hit(hits[i], test::octomap_cast(*reference, rays[i], true, -1.0))) << i;
  EXPECT_TRUE(hits[0].hit);
  EXPECT_FALSE(hits[1].hit);
  EXPECT_EQ(hits[1].end_key.x, 0);  // the lower edge of the key range
}

TEST(ClassGrid, UnchangedTreeKeepsItsGridForSmallBatches) {
  // Batches far too small to pay for a grid each: the caster builds one for the tree it was
  // promised stays unchanged and casts every later batch on it; other trees are unaffected.
  const Octree& tree = test::ouster_tree();
  const std::vector<Ray> rays = test::hostile_rays(0.2, 3000);
  const Octree other(tree.resolution_m(), tree.params());
  RayCaster caster(2);
  caster.assume_unchanged(tree);
  std::vector<RayHit> hits;
  for (std::size_t first = 0; first < rays.size(); first += 1000) {
    const std::span<const Ray> batch = std::span(rays).subspan(first, 1000);
    caster.cast(tree, batch, false, 30.0, hits);
    for (std::size_t i = 0; i < batch.size(); ++i)
      ASSERT_TRUE(test::same_hit(hits[i], test::octomap_cast(test::ouster_octomap(), batch[i], false, 30.0))) << first + i;
    caster.cast(other, batch, false, 30.0, hits);
    for (const RayHit& hit : hits) ASSERT_FALSE(hit.hit);
  }
}

}  // namespace
}  // namespace octoray
