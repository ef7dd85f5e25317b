// SPDX-License-Identifier: BSD-3-Clause
// cast_ray, cast_rays and compute_ray_keys against liboctomap's castRay and
// computeRayKeys on the same tree (the Ouster map at 0.2 m) for ordinary and hostile rays.
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace octoray {
namespace {

std::string describe(const Ray& ray) {
  std::ostringstream text;
  text.precision(9);
  text << "origin " << ray.origin_m.transpose() << " direction " << ray.direction.transpose();
  return text.str();
}

std::string describe(const RayHit& hit) {
  std::ostringstream text;
  text.precision(9);
  text << "hit " << hit.hit << " has_end " << hit.has_end << " key " << hit.end_key.x << "," << hit.end_key.y << ","
       << hit.end_key.z << " end " << hit.end_m.transpose();
  return text.str();
}

void expect_same_casts(const std::vector<Ray>& rays, bool ignore_unknown, double max_range_m) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  std::size_t hits = 0, with_end = 0;
  for (const Ray& ray : rays) {
    const RayHit expected = test::octomap_cast(reference, ray, ignore_unknown, max_range_m);
    const RayHit got = tree.cast_ray(ray.origin_m, ray.direction, ignore_unknown, max_range_m);
    ASSERT_TRUE(test::same_hit(got, expected))
        << describe(ray) << " ignore_unknown " << ignore_unknown << " max_range " << max_range_m << "\n  octoray "
        << describe(got) << "\n  octomap " << describe(expected);
    hits += expected.hit;
    with_end += expected.has_end;
  }
  // The rays must exercise both answers, or the comparison proves little.
  EXPECT_GT(hits, 0u);
  EXPECT_LT(hits, rays.size());
  EXPECT_GT(with_end, 0u);
}

TEST(CastRay, SameAsOctoMapOnOusterMap) {
  const auto rays = test::hostile_rays(0.2, 3000);
  for (const double max_range_m : {-1.0, 0.0, 5.0, 30.0}) expect_same_casts(rays, false, max_range_m);
  expect_same_casts(rays, true, 30.0);
  expect_same_casts(rays, true, 7.3);
}

TEST(CastRay, IgnoringUnknownUpToTheKeyRangeEdge) {
  // No max range and unknown space ignored: rays walk to the edge of the key range.
  expect_same_casts(test::hostile_rays(0.2, 0), true, -1.0);
}

TEST(CastRay, SpecialCases) {
  const Octree& tree = test::ouster_tree();
  const Eigen::Vector3f origin = test::ouster_scans()[0].origin_world;
  // Zero and NaN directions: false and no end (castRay leaves `end` as it was).
  for (const Eigen::Vector3f d : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(std::nanf(""), 0, 0)}) {
    const RayHit hit = tree.cast_ray(origin, d, true);
    EXPECT_FALSE(hit.hit);
    EXPECT_FALSE(hit.has_end);
  }
  // Origin outside the key range.
  EXPECT_FALSE(tree.cast_ray(Eigen::Vector3f(1e6f, 0, 0), Eigen::Vector3f(1, 0, 0)).has_end);
  // Origin in an occupied voxel: a hit at that voxel's centre.
  for (const LeafView& leaf : tree.leaves()) {
    if (leaf.depth != kTreeDepth || !tree.is_occupied(leaf.log_odds)) continue;
    const Eigen::Vector3f inside = leaf.center_m.cast<float>() + Eigen::Vector3f(0.03f, -0.04f, 0.05f);
    const RayHit hit = tree.cast_ray(inside, Eigen::Vector3f(0, 0, 1));
    EXPECT_TRUE(hit.hit);
    EXPECT_EQ(hit.end_key, leaf.key);
    EXPECT_EQ(hit.end_m, leaf.center_m.cast<float>());
    break;
  }
  // An empty tree: every origin is unknown.
  const Octree empty(0.2, test::ouster_tree().params());
  const RayHit unknown = empty.cast_ray(origin, Eigen::Vector3f(1, 0, 0));
  EXPECT_FALSE(unknown.hit);
  EXPECT_TRUE(unknown.has_end);
}

TEST(CastRays, ParallelEqualsSerialInInputOrder) {
  const Octree& tree = test::ouster_tree();
  const auto rays = test::hostile_rays(0.2, 20000);
  for (const int threads : {1, 2, 3}) {
    RayCaster caster(threads);
    EXPECT_EQ(caster.threads(), threads);
    std::vector<RayHit> hits;
    caster.cast(tree, rays, false, 30.0, hits);
    ASSERT_EQ(hits.size(), rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
      ASSERT_TRUE(test::same_hit(hits[i], tree.cast_ray(rays[i].origin_m, rays[i].direction, false, 30.0))) << i;
  }
  const auto hits = tree.cast_rays(rays, true, 12.0, 2);
  for (std::size_t i = 0; i < rays.size(); i += 97)
    ASSERT_TRUE(test::same_hit(hits[i], test::octomap_cast(test::ouster_octomap(), rays[i], true, 12.0))) << i;
}

TEST(ComputeRayKeys, SameKeysInTheSameOrder) {
  const Octree& tree = test::ouster_tree();
  const octomap::OcTree& reference = test::ouster_octomap();
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> segments;
  for (const Ray& ray : test::hostile_rays(0.2, 2000)) {
    segments.emplace_back(ray.origin_m, ray.origin_m + ray.direction);
    segments.emplace_back(ray.origin_m, ray.origin_m + ray.direction * 7.77f);
  }
  segments.emplace_back(Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(0.15f, 0.12f, 0.11f));  // one voxel
  segments.emplace_back(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1e6f, 0, 0));                    // end out of range
  std::vector<Key> keys;
  octomap::KeyRay expected;
  std::size_t dropped = 0, empty = 0;
  for (const auto& [origin, end] : segments) {
    const bool expected_ok = reference.computeRayKeys(test::to_point3d(origin), test::to_point3d(end), expected);
    ASSERT_EQ(tree.compute_ray_keys(origin, end, keys), expected_ok) << origin.transpose() << " -> " << end.transpose();
    dropped += !expected_ok;
    empty += expected_ok && expected.size() == 0;
    ASSERT_EQ(keys.size(), expected.size()) << origin.transpose() << " -> " << end.transpose();
    std::size_t i = 0;
    for (const auto& key : expected) {
      ASSERT_EQ(keys[i], (Key{key[0], key[1], key[2]})) << "key " << i << " of " << origin.transpose() << " -> "
                                                        << end.transpose();
      ++i;
    }
  }
  EXPECT_GT(dropped, 0u);
  EXPECT_GT(empty, 0u);
}

}  // namespace
}  // namespace octoray
