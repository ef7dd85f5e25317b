// SPDX-License-Identifier: BSD-3-Clause
// The lanes' batched ray setup against the specification, ray by ray: every walk LaneFeed
// sets up, in order, bit for bit start_ray_with_keys' walk of the same point, and the same
// occupied keys and counters, for every mixture of ray kinds (walks, cut walks, empty,
// dropped, non-finite) in every place of a batch of four, and for every tail length.
#include "core/lane_feed.hpp"
#include "core/ray_lanes.hpp"
#include "core/trace_points.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

namespace octoray::detail {
namespace {

/// A walk's fields as the lanes hold them, compared bit for bit.
using WalkBits = std::array<uint64_t, 12>;

uint64_t pack(const uint16_t key[3]) {
  return uint64_t{key[0]} | (uint64_t{key[1]} << 16) | (uint64_t{key[2]} << 32);
}

struct FedRays {
  std::vector<WalkBits> walks;
  UpdateList ray_end_updates;  ///< occupied ends and the origin's free key
  RayCounters counters;
};

/// trace_points' setup of each point, the walks themselves not taken.
FedRays specification(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
                      const TraversalParams& params) {
  FedRays fed;
  KeyCollector collector;
  KeyCollector::Cursor cursor(collector);
  for (const Eigen::Vector3f& point : points) {
    if (!is_finite(point)) {
      ++fed.counters.non_finite_points;
      continue;
    }
    ++fed.counters.rays;
    const RayEnd ray = ray_end(origin, point, params);
    RayWalk walk;
    const RayStart start = start_ray(origin, ray.end, params, walk);
    if (start == RayStart::dropped) ++fed.counters.dropped_rays;
    if (ray.hit)
      if (const auto key = point_to_key(point, params.inverse_resolution)) cursor.add_occupied(*key);
    if (start != RayStart::walk) continue;
    cursor.add_free(Key{walk.key[0], walk.key[1], walk.key[2]});
    ++fed.counters.ray_steps;
    WalkBits bits{};
    for (int axis = 0; axis < 3; ++axis) {
      bits[axis] = std::bit_cast<uint64_t>(walk.t_max[axis]);
      bits[3 + axis] = std::bit_cast<uint64_t>(walk.t_delta[axis]);
      bits[6 + axis] = uint64_t{static_cast<uint16_t>(walk.step[axis])} << (16 * axis);
    }
    bits[9] = std::bit_cast<uint64_t>(static_cast<double>(walk.length));
    bits[10] = pack(walk.key);
    bits[11] = pack(walk.target);
    fed.walks.push_back(bits);
  }
  collector.extract_sorted(fed.ray_end_updates);
  return fed;
}

FedRays feed_lanes(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
                   const TraversalParams& params) {
  FedRays fed;
  KeyCollector collector;
  LaneFeed feed(origin, points, params, fed.counters, collector);
  do {
    feed.fill();
    const ReadyWalks& w = feed.walks;
    for (std::size_t i = feed.taken(); i < feed.taken() + feed.ready(); ++i) {
      EXPECT_EQ(w.active[i], ~uint64_t{0});
      WalkBits bits{};
      for (int axis = 0; axis < 3; ++axis) {
        bits[axis] = std::bit_cast<uint64_t>(w.t_max[axis][i]);
        bits[3 + axis] = std::bit_cast<uint64_t>(w.t_delta[axis][i]);
        bits[6 + axis] = w.step[axis][i];
      }
      bits[9] = std::bit_cast<uint64_t>(w.length[i]);
      bits[10] = w.key[i];
      bits[11] = w.target[i];
      fed.walks.push_back(bits);
    }
    feed.take(feed.ready());
    // The slots after the last walk stop the lanes that read them.
    for (std::size_t i = feed.taken(); i < feed.taken() + 4; ++i) EXPECT_EQ(w.active[i], 0u);
  } while (!feed.used_up());
  collector.extract_sorted(fed.ray_end_updates);
  return fed;
}

void expect_same_feed(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
                      const TraversalParams& params, const char* what) {
  const FedRays spec = specification(origin, points, params);
  const FedRays lanes = feed_lanes(origin, points, params);
  ASSERT_EQ(lanes.walks.size(), spec.walks.size()) << what;
  for (std::size_t i = 0; i < spec.walks.size(); ++i) ASSERT_EQ(lanes.walks[i], spec.walks[i]) << what << ", walk " << i;
  EXPECT_TRUE(lanes.ray_end_updates == spec.ray_end_updates) << what;
  EXPECT_TRUE(lanes.counters == spec.counters) << what;
}

/// Points of every kind from an origin near the key range's +x edge (3276.8 m at 0.1 m),
/// with a max range of 2 m, where both hit and cut rays can leave the key range.
const Eigen::Vector3f kEdgeOrigin(3276.25f, 0.15f, -0.35f);
const TraversalParams kEdgeParams = make_traversal_params(0.1, 2.0);

std::vector<Eigen::Vector3f> ray_kinds() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Eigen::Vector3f o = kEdgeOrigin;
  return {
      o + Eigen::Vector3f(-0.7f, 0.3f, 0.2f),    // a hit walk
      o + Eigen::Vector3f(-3.0f, 1.0f, -0.5f),   // a walk cut at the max range
      o + Eigen::Vector3f(0.0f, 0.0f, -1.3f),    // a hit walk along z only
      o + Eigen::Vector3f(0.01f, 0.01f, 0.0f),   // empty: the origin's voxel
      Eigen::Vector3f(3276.9f, 0.15f, -0.35f),   // a hit outside the key range: dropped
      o + Eigen::Vector3f(5.0f, 0.0f, 0.0f),     // cut outside the key range: dropped
      Eigen::Vector3f(nan, 0.0f, 0.0f),          // non-finite
      Eigen::Vector3f(0.0f, -inf, 0.0f),         // non-finite
      o + Eigen::Vector3f(-2.0f, 0.0f, 0.0f),    // exactly at the max range: a hit
  };
}

/// All mixtures of `kinds` in the four places of a batch, one batch after the other.
std::vector<Eigen::Vector3f> every_batch_of(const std::vector<Eigen::Vector3f>& kinds) {
  std::vector<Eigen::Vector3f> points;
  const std::size_t n = kinds.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      for (std::size_t c = 0; c < n; ++c)
        for (std::size_t d = 0; d < n; ++d)
          for (const std::size_t kind : {a, b, c, d}) points.push_back(kinds[kind]);
  return points;
}

TEST(LaneFeed, EveryMixtureOfRayKindsInEveryPlaceOfABatch) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  const std::vector<Eigen::Vector3f> points = every_batch_of(ray_kinds());
  expect_same_feed(kEdgeOrigin, points, kEdgeParams, "max range 2 m");
  expect_same_feed(kEdgeOrigin, points, make_traversal_params(0.1, -1.0), "no max range");
  expect_same_feed(kEdgeOrigin, points, make_traversal_params(0.2, 0.5), "0.2 m, max range 0.5 m");
}

TEST(LaneFeed, EveryTailLength) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  const std::vector<Eigen::Vector3f> kinds = ray_kinds();
  for (std::size_t count = 0; count <= 2 * kinds.size(); ++count) {
    std::vector<Eigen::Vector3f> points;
    for (std::size_t i = 0; i < count; ++i) points.push_back(kinds[(i * 5 + count) % kinds.size()]);
    expect_same_feed(kEdgeOrigin, points, kEdgeParams, "a tail");
  }
}

TEST(LaneFeed, AnOriginOutsideTheKeyRangeDropsEveryRay) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  const Eigen::Vector3f origin(3277.0f, 0.0f, 0.0f);
  std::vector<Eigen::Vector3f> points = ray_kinds();
  points.push_back(Eigen::Vector3f(3276.0f, 0.0f, 0.0f));  // a hit inside: occupied, though dropped
  const FedRays spec = specification(origin, points, kEdgeParams);
  EXPECT_EQ(spec.counters.dropped_rays, spec.counters.rays);
  EXPECT_FALSE(spec.ray_end_updates.empty());
  expect_same_feed(origin, points, kEdgeParams, "origin outside");
}

/// The whole lane walk over the same mixtures: the keys and counters of trace_points.
TEST(LaneFeed, LaneWalksOfEveryMixtureEqualTheSpecification) {
  if (!ray_lanes_available()) GTEST_SKIP() << "no AVX2 on this CPU: the stage runs the specification itself";
  const std::vector<Eigen::Vector3f> points = every_batch_of(ray_kinds());
  KeyCollector spec_keys, lane_keys;
  RayCounters spec_counters, lane_counters;
  trace_points(kEdgeOrigin, points, kEdgeParams, spec_keys, spec_counters);
  trace_points_in_lanes(kEdgeOrigin, points, kEdgeParams, lane_keys, lane_counters);
  UpdateList spec_updates, lane_updates;
  spec_keys.extract_sorted(spec_updates);
  lane_keys.extract_sorted(lane_updates);
  EXPECT_GT(spec_counters.ray_steps, spec_counters.rays);
  EXPECT_TRUE(lane_updates == spec_updates);
  EXPECT_TRUE(lane_counters == spec_counters);
}

}  // namespace
}  // namespace octoray::detail
