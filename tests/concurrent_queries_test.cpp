// SPDX-License-Identifier: BSD-3-Clause
// Octree's thread-safety promise: const queries (search, cast_ray, cast_rays, leaf
// ranges, compute_ray_keys) from several threads at once on one tree, with no writer,
// answer exactly what they answer one at a time.
#include "support/query_scene.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace octoray {
namespace {

struct Answers {
  std::vector<float> searched;  ///< log-odds found, NaN for unknown
  std::vector<RayHit> hits;
  std::vector<Key> leaf_keys;
  std::vector<Key> ray_keys;
};

Answers ask(const Octree& tree, const std::vector<Key>& keys, const std::vector<Ray>& rays, const KeyBox& box,
            bool batch) {
  Answers a;
  for (const Key& key : keys) {
    const auto node = tree.search(key);
    a.searched.push_back(node ? node->log_odds : std::nanf(""));
  }
  if (batch) {
    a.hits = tree.cast_rays(rays, false, 30.0, 2);  // each thread with its own task arena
  } else {
    for (const Ray& ray : rays) a.hits.push_back(tree.cast_ray(ray.origin_m, ray.direction, false, 30.0));
  }
  for (const LeafView& leaf : tree.leaves_in(box, 15)) a.leaf_keys.push_back(leaf.key);
  std::vector<Key> keys_of_ray;
  for (std::size_t i = 0; i < rays.size(); i += 10) {
    tree.compute_ray_keys(rays[i].origin_m, rays[i].origin_m + rays[i].direction * 5.0f, keys_of_ray);
    a.ray_keys.insert(a.ray_keys.end(), keys_of_ray.begin(), keys_of_ray.end());
  }
  return a;
}

void expect_equal(const Answers& got, const Answers& expected, int thread) {
  ASSERT_EQ(got.searched.size(), expected.searched.size());
  for (std::size_t i = 0; i < got.searched.size(); ++i)
    ASSERT_TRUE(got.searched[i] == expected.searched[i] || (std::isnan(got.searched[i]) && std::isnan(expected.searched[i])))
        << "thread " << thread << " key " << i;
  ASSERT_EQ(got.hits.size(), expected.hits.size());
  for (std::size_t i = 0; i < got.hits.size(); ++i)
    ASSERT_TRUE(test::same_hit(got.hits[i], expected.hits[i])) << "thread " << thread << " ray " << i;
  EXPECT_EQ(got.leaf_keys, expected.leaf_keys) << "thread " << thread;
  EXPECT_EQ(got.ray_keys, expected.ray_keys) << "thread " << thread;
}

TEST(ConcurrentQueries, ReadersOnOneTreeAnswerAsOneReader) {
  const Octree& tree = test::ouster_tree();
  const auto rays = test::hostile_rays(0.2, 6000);
  std::vector<Key> keys;
  for (const Ray& ray : rays)
    if (const auto key = tree.coord_to_key((ray.origin_m + ray.direction).cast<double>())) keys.push_back(*key);
  const Key o = *tree.coord_to_key(test::ouster_scans()[2].origin_world.cast<double>());
  const KeyBox box{Key{uint16_t(o.x - 60), uint16_t(o.y - 60), uint16_t(o.z - 10)},
                   Key{uint16_t(o.x + 60), uint16_t(o.y + 60), uint16_t(o.z + 10)}};

  const Answers serial = ask(tree, keys, rays, box, false);
  ASSERT_GT(serial.leaf_keys.size(), 1000u);

  constexpr int kThreads = 4;
  std::vector<Answers> answers(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] { answers[t] = ask(tree, keys, rays, box, t % 2 == 1); });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) expect_equal(answers[t], serial, t);
}

}  // namespace
}  // namespace octoray
