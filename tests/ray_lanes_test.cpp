// SPDX-License-Identifier: BSD-3-Clause
// The lane walks (AVX2, AVX-512, and the dispatch between them) against the serial
// specification: the same sorted unique updates and the same counters, on rays chosen for the
// walk's corner cases (voxel borders, axis-aligned and diagonal rays, rays cut at the max range,
// dropped rays, non-finite points).
#include "core/ray_lanes.hpp"
#include "core/trace_points.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace octoray::detail {
namespace {

struct Traced {
  UpdateList updates;
  RayCounters counters;
};

/// The specification's trace_points, the dispatching trace_points_in_lanes, or one
/// instruction set's lanes.
enum class Walk { specification, dispatched, avx2, avx512 };

Traced trace(Walk walk, const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
             const TraversalParams& params) {
  KeyCollector collector;
  Traced traced;
  switch (walk) {
    case Walk::specification: trace_points(origin, points, params, collector, traced.counters); break;
    case Walk::dispatched: trace_points_in_lanes(origin, points, params, collector, traced.counters); break;
    case Walk::avx2: trace_points_with_isa(LaneIsa::avx2, origin, points, params, collector, traced.counters); break;
    case Walk::avx512:
      trace_points_with_isa(LaneIsa::avx512, origin, points, params, collector, traced.counters);
      break;
  }
  collector.extract_sorted(traced.updates);
  return traced;
}

void expect_same(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points, double resolution_m,
                 double max_range_m) {
  const TraversalParams params = make_traversal_params(resolution_m, max_range_m);
  const Traced spec = trace(Walk::specification, origin, points, params);
  EXPECT_GT(spec.counters.ray_steps, 0u);
  // Each instruction set this CPU has, whichever the dispatch picks.
  std::vector<Walk> walks = {Walk::dispatched};
  if (lane_isa_available(LaneIsa::avx2)) walks.push_back(Walk::avx2);
  if (lane_isa_available(LaneIsa::avx512)) walks.push_back(Walk::avx512);
  for (const Walk walk : walks) {
    const Traced lanes = trace(walk, origin, points, params);
    EXPECT_TRUE(lanes.updates == spec.updates)
        << "walk " << static_cast<int>(walk) << ", resolution " << resolution_m << ", max range " << max_range_m;
    EXPECT_TRUE(lanes.counters == spec.counters) << "walk " << static_cast<int>(walk);
  }
}

TEST(RayLanes, RandomRaysEqualTheSpecification) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f);
  for (const double resolution_m : {0.05, 0.1, 0.2, 0.37}) {
    for (int scan = 0; scan < 2; ++scan) {
      const Eigen::Vector3f origin(coordinate(rng) / 4, coordinate(rng) / 4, coordinate(rng) / 8);
      std::vector<Eigen::Vector3f> points(3001);
      for (auto& p : points) p = Eigen::Vector3f(coordinate(rng), coordinate(rng), coordinate(rng) / 4);
      expect_same(origin, points, resolution_m, 30.0);
      expect_same(origin, points, resolution_m, -1.0);
    }
  }
}

TEST(RayLanes, BordersAxesDropsAndNonFinitePoints) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f origin : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.1f, 0.2f, 0.3f),
                                       Eigen::Vector3f(-0.05f, 0.15f, 0.25f)}) {
    std::vector<Eigen::Vector3f> points;
    for (int i = -20; i <= 20; ++i) {
      const float v = 0.1f * static_cast<float>(i);  // on voxel borders at 0.1 m
      points.emplace_back(v, 0, 0), points.emplace_back(0, v, 0), points.emplace_back(0, 0, v);
      points.emplace_back(v, v, 0), points.emplace_back(v, -v, v), points.emplace_back(2 * v, v, -v);
      points.emplace_back(v, 0.05f, 0.05f), points.emplace_back(origin + Eigen::Vector3f(0.01f * i, 0, 0));
    }
    points.emplace_back(nan, 0, 0), points.emplace_back(0, inf, 0);
    points.emplace_back(1e5f, 0, 0), points.emplace_back(-4000.0f, 3.0f, 1.0f);  // outside the key range at 0.1 m
    points.emplace_back(origin);                                               // an empty ray
    expect_same(origin, points, 0.1, -1.0);
    expect_same(origin, points, 0.1, 1.0);
    expect_same(origin, points, 0.2, 2.5);
  }
}

TEST(RayLanes, LanesSharingAWordInOneStepKeepEveryBit) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  // The origin voxel is the first of its 4x4x4 word (keys 32768 + 0..3 per axis), so rays
  // along these directions, taken by the lanes together, set different bits of that word in
  // the same steps and leave it in the same step: each lane's bits must reach the word, as
  // they would not through a scatter of the lanes' words.
  const Eigen::Vector3f origin(0.05f, 0.05f, 0.05f);
  const std::vector<Eigen::Vector3f> directions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1},
                                                   {0, 1, 1}, {1, 1, 1}, {2, 1, 0}, {0, 2, 1}, {1, 0, 2}};
  std::vector<Eigen::Vector3f> leaving, ending;
  for (int repeat = 0; repeat < 3; ++repeat)
    for (const Eigen::Vector3f& direction : directions) leaving.push_back(origin + 0.6f * direction);
  // Rays that end inside the word, 1 to 3 voxels out: a lane's next ray then goes on in the
  // word its last one left unwritten.
  for (int length = 1; length <= 3; ++length)
    for (const Eigen::Vector3f& direction : directions)
      ending.push_back(origin + 0.1f * static_cast<float>(length) * direction);
  expect_same(origin, leaving, 0.1, -1.0);
  expect_same(origin, ending, 0.1, -1.0);
  std::vector<Eigen::Vector3f> both = ending;
  both.insert(both.end(), leaving.begin(), leaving.end());
  expect_same(origin, both, 0.1, -1.0);
  expect_same(origin, both, 0.1, 0.35);  // cut inside the word
}

}  // namespace
}  // namespace octoray::detail
