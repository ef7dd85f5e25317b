// SPDX-License-Identifier: BSD-3-Clause
// The AVX2 lane walk against the serial specification: the same sorted unique updates and
// the same counters, on rays chosen for the walk's corner cases (voxel borders, axis-aligned
// and diagonal rays, rays cut at the max range, dropped rays, non-finite points).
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
  std::vector<VoxelUpdate> updates;
  RayCounters counters;
};

Traced trace(bool lanes, const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
             const TraversalParams& params) {
  KeyCollector collector;
  Traced traced;
  if (lanes) trace_points_in_lanes(origin, points, params, collector, traced.counters);
  else trace_points(origin, points, params, collector, traced.counters);
  collector.extract_sorted(traced.updates);
  return traced;
}

void expect_same(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points, double resolution_m,
                 double max_range_m) {
  const TraversalParams params = make_traversal_params(resolution_m, max_range_m);
  const Traced spec = trace(false, origin, points, params);
  const Traced lanes = trace(true, origin, points, params);
  EXPECT_TRUE(lanes.updates == spec.updates) << "resolution " << resolution_m << ", max range " << max_range_m;
  EXPECT_TRUE(lanes.counters == spec.counters);
  EXPECT_GT(spec.counters.ray_steps, 0u);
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

}  // namespace
}  // namespace octoray::detail
