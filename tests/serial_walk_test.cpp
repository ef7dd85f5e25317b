// SPDX-License-Identifier: BSD-3-Clause
// The serial stage's walk (one integer key, the collector's brick cursor) against a plain
// transcription of OctoMap 1.9.7's computeRayKeys and computeUpdate (arrays indexed by dim,
// std::set), and the transcription against liboctomap itself: on rays along voxel borders,
// axis-parallel rays, zero and negative components, ties, rays cut at the max range, rays
// across the whole key range and rays ending at its edges.
#include "core/trace_points.hpp"

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

namespace octoray::detail {
namespace {

/// OcTreeBaseImpl::coordToKeyChecked for one coordinate.
bool reference_key(double coordinate, double resolution, uint16_t& key) {
  const double scaled = std::floor((1.0 / resolution) * coordinate);
  if (!(scaled >= -kTreeMaxVal && scaled < kTreeMaxVal)) return false;
  key = static_cast<uint16_t>(static_cast<int>(scaled) + kTreeMaxVal);
  return true;
}

bool reference_key(const Eigen::Vector3f& p, double resolution, std::array<uint16_t, 3>& key) {
  return reference_key(p.x(), resolution, key[0]) && reference_key(p.y(), resolution, key[1]) &&
         reference_key(p.z(), resolution, key[2]);
}

/// octomath::Vector3::norm(): the squares summed in float, the root in double.
double reference_norm(const Eigen::Vector3f& v) { return std::sqrt(double(v.x() * v.x() + v.y() * v.y() + v.z() * v.z())); }

/// OcTreeBaseImpl::computeRayKeys, statement for statement; counts in `length_stops` the
/// walks stopped beyond the ray's length rather than at the end key.
bool reference_ray_keys(const Eigen::Vector3f& origin, const Eigen::Vector3f& end, double resolution,
                        std::vector<Key>& ray, std::size_t* length_stops = nullptr) {
  ray.clear();
  std::array<uint16_t, 3> key_origin, key_end;
  if (!reference_key(origin, resolution, key_origin) || !reference_key(end, resolution, key_end)) return false;
  if (key_origin == key_end) return true;
  ray.push_back(Key{key_origin[0], key_origin[1], key_origin[2]});

  Eigen::Vector3f direction = end - origin;
  const float length = static_cast<float>(reference_norm(direction));
  for (int i = 0; i < 3; ++i) direction[i] /= length;

  int step[3];
  double t_max[3], t_delta[3];
  std::array<uint16_t, 3> current_key = key_origin;
  for (int i = 0; i < 3; ++i) {
    if (direction[i] > 0.0) step[i] = 1;
    else if (direction[i] < 0.0) step[i] = -1;
    else step[i] = 0;
    if (step[i] != 0) {
      double voxel_border = (double(int(current_key[i]) - kTreeMaxVal) + 0.5) * resolution;
      voxel_border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (voxel_border - origin[i]) / direction[i];
      t_delta[i] = resolution / std::fabs(direction[i]);
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  while (true) {
    unsigned dim;
    if (t_max[0] < t_max[1]) dim = t_max[0] < t_max[2] ? 0 : 2;
    else dim = t_max[1] < t_max[2] ? 1 : 2;
    current_key[dim] = static_cast<uint16_t>(current_key[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (current_key == key_end) break;
    const double dist_from_origin = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (dist_from_origin > length) {
      if (length_stops) ++*length_stops;
      break;
    }
    ray.push_back(Key{current_key[0], current_key[1], current_key[2]});
  }
  return true;
}

/// OccupancyOcTreeBase::computeUpdate without a bounding box: the scan's updates, sorted;
/// `ray_keys` counts the free keys of all rays, repeats included (the stage's ray steps).
UpdateList reference_updates(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& points,
                             double resolution, double max_range, std::size_t& ray_keys) {
  std::set<uint64_t> free_cells, occupied_cells;
  std::vector<Key> ray;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    if (max_range < 0.0 || reference_norm(p - origin) <= max_range) {
      if (reference_ray_keys(origin, p, resolution, ray))
        for (const Key& key : ray) free_cells.insert(morton_code(key));
      ray_keys += ray.size();
      std::array<uint16_t, 3> key;
      if (reference_key(p, resolution, key)) occupied_cells.insert(morton_code(Key{key[0], key[1], key[2]}));
    } else {
      Eigen::Vector3f direction = p - origin;
      const double norm = reference_norm(direction);
      if (norm > 0) direction /= static_cast<float>(norm);
      const Eigen::Vector3f new_end = origin + direction * static_cast<float>(max_range);
      if (reference_ray_keys(origin, new_end, resolution, ray))
        for (const Key& key : ray) free_cells.insert(morton_code(key));
      ray_keys += ray.size();
    }
  }
  UpdateList updates;
  for (const uint64_t code : free_cells)
    if (!occupied_cells.count(code)) updates.push_back(code << 1);
  for (const uint64_t code : occupied_cells) updates.push_back((code << 1) | 1);
  std::sort(updates.begin(), updates.end());
  return updates;
}

/// Segments chosen for the walk's corner cases at `resolution`.
std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> hostile_segments(double resolution) {
  const float r = static_cast<float>(resolution);
  std::vector<Eigen::Vector3f> origins = {
      {0, 0, 0},                                    // on a voxel corner
      {0.5f * r, 0.5f * r, 0.5f * r},               // a voxel centre: diagonal ties
      {3 * r, -2 * r, 5 * r},                       // on borders, away from 0
      {-1.37f, 2.71f, -0.03f},                      // anywhere, negative components
      {-float(kTreeMaxVal) * r + 0.5f * r, 0, 0}};  // in the lowest voxel of x
  std::vector<Eigen::Vector3f> ends;
  // Every direction of {-1, 0, 1}^3: axis-parallel, zero components, negative, diagonal.
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx || dy || dz)
          for (const float length : {0.3f * r, r, 7 * r, 7.77f, 41.3f})
            ends.push_back(Eigen::Vector3f(float(dx), float(dy), float(dz)) * length);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-20.0f, 20.0f);
  std::uniform_int_distribution<int> border(-60, 60);
  for (int i = 0; i < 400; ++i) {
    ends.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    ends.push_back(Eigen::Vector3f(float(border(rng)), float(border(rng)), float(border(rng))) * r);  // on borders
    ends.emplace_back(float(border(rng)) * r, coordinate(rng), 0.0f);  // on an x border, in the z = 0 plane
  }
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> segments;
  for (const auto& origin : origins)
    for (const auto& offset : ends) segments.emplace_back(origin, origin + offset);
  // Across the whole key range of x, and to just inside and outside both of its edges.
  const float low_edge = -float(kTreeMaxVal) * r, high_edge = float(kTreeMaxVal) * r;
  segments.emplace_back(Eigen::Vector3f(low_edge + 0.5f * r, 0.1f, 0.2f), Eigen::Vector3f(high_edge - 0.5f * r, 3.f, -1.f));
  for (const float edge : {low_edge, high_edge}) {
    float end = edge;
    for (int i = 0; i < 8; ++i, end = std::nextafter(end, 0.0f))
      segments.emplace_back(Eigen::Vector3f(edge * 0.999f, 0.3f, 0.1f), Eigen::Vector3f(end, 0.31f, 0.4f));
    segments.emplace_back(Eigen::Vector3f(edge * 0.999f, 0.3f, 0.1f),
                          Eigen::Vector3f(std::nextafter(edge, 2 * edge), 0.3f, 0.1f));  // dropped
  }
  return segments;
}

TEST(SerialWalk, WalkKeyStepsWrapLikeUint16AndStayInTheirField) {
  const uint16_t corner[3] = {0, 65535, 7};
  WalkKey key = WalkKey::of(corner);
  key.fields += WalkKey::step_of(0, -1);
  key.fields += WalkKey::step_of(1, 1);
  key.fields += WalkKey::step_of(2, -1);
  EXPECT_TRUE(key.key() == (Key{65535, 0, 6}));
  for (int i = 0; i < 65536 + 2; ++i) key.fields += WalkKey::step_of(0, 1);  // a walk's longest excursion
  EXPECT_TRUE(key.key() == (Key{1, 0, 6}));
  EXPECT_FALSE(key == WalkKey::of(corner));
}

/// Every voxel of bricks inside and at the ends of the key range, random keys, and walk keys
/// stepped past the range's ends (fields outside the key's 16 bits, keys wrapped): each
/// walk cursor sets the bits that a Cursor sets for the walk keys' keys.
template <class WalkCursor>
void expect_walk_cursor_sets_the_bits_of_the_keys() {
  std::mt19937 rng(3);
  std::vector<WalkKey> walk_keys;
  for (unsigned local = 0; local < 512; ++local)
    for (const uint16_t base : {uint16_t{0}, uint16_t{8 * 4000}, uint16_t{65528}}) {
      const uint16_t fields[3] = {uint16_t(base + (local & 7)), uint16_t(base + ((local >> 3) & 7)),
                                  uint16_t(base + (local >> 6))};
      walk_keys.push_back(WalkKey::of(fields));
    }
  for (int i = 0; i < 5000; ++i) {
    const uint16_t fields[3] = {uint16_t(rng()), uint16_t(rng()), uint16_t(rng())};
    walk_keys.push_back(WalkKey::of(fields));
  }
  const uint16_t corner[3] = {3, 65532, 0};
  for (int axis = 0; axis < 3; ++axis)
    for (const int step : {-1, 1}) {
      WalkKey key = WalkKey::of(corner);
      for (int i = 0; i < 20; ++i) {
        key.fields += WalkKey::step_of(axis, step);
        walk_keys.push_back(key);
      }
    }
  KeyCollector by_key, by_walk_key;
  KeyCollector::Cursor key_cursor(by_key);
  WalkCursor walk_key_cursor(by_walk_key);
  for (const WalkKey& key : walk_keys) {
    key_cursor.add_free(key.key());
    walk_key_cursor.add_free(key);
  }
  UpdateList expected, updates;
  by_key.extract_sorted(expected);
  by_walk_key.extract_sorted(updates);
  EXPECT_GT(expected.size(), 3 * 512 + 5000u);
  EXPECT_TRUE(updates == expected);
}

TEST(SerialWalk, CollectorSetsTheSameBitForAWalkKeyAsForItsKey) {
  expect_walk_cursor_sets_the_bits_of_the_keys<KeyCollector::BrickChangeCursor>();
  expect_walk_cursor_sets_the_bits_of_the_keys<KeyCollector::EveryStepCursor>();
}

TEST(SerialWalk, RayKeysEqualAPlainComputeRayKeysAndLiboctomap) {
  for (const double resolution : {0.2, 0.1, 0.05, 0.37}) {
    const TraversalParams params = make_traversal_params(resolution, -1.0);
    octomap::OcTree octomap_tree(resolution);
    std::vector<Key> reference, walked;
    octomap::KeyRay octomap_ray;
    std::size_t dropped = 0, steps = 0, length_stops = 0;
    for (const auto& [origin, end] : hostile_segments(resolution)) {
      const bool reference_ok = reference_ray_keys(origin, end, resolution, reference, &length_stops);
      walked.clear();
      const bool walked_ok = compute_ray_keys(origin, end, params, [&](const Key& key) { walked.push_back(key); });
      ASSERT_EQ(walked_ok, reference_ok) << origin.transpose() << " -> " << end.transpose();
      ASSERT_TRUE(walked == reference) << origin.transpose() << " -> " << end.transpose() << " at " << resolution;
      ASSERT_EQ(octomap_tree.computeRayKeys(octomap::point3d(origin.x(), origin.y(), origin.z()),
                                            octomap::point3d(end.x(), end.y(), end.z()), octomap_ray),
                reference_ok);
      ASSERT_EQ(octomap_ray.size(), reference.size());
      std::size_t i = 0;
      for (const octomap::OcTreeKey& key : octomap_ray) ASSERT_TRUE((Key{key[0], key[1], key[2]}) == reference[i++]);
      dropped += !reference_ok;
      steps += reference.size();
    }
    EXPECT_GT(dropped, 0u);
    EXPECT_GT(steps, 60000u);  // the ray across the key range is walked
    EXPECT_GT(length_stops, 100u);  // the walk's test of the length is exercised
  }
}

TEST(SerialWalk, ScanUpdatesEqualAPlainComputeUpdate) {
  for (const double resolution : {0.2, 0.1, 0.37}) {
    for (const double max_range : {-1.0, 5.0, 30.0}) {
      const TraversalParams params = make_traversal_params(resolution, max_range);
      std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> segments = hostile_segments(resolution);
      // Scans of one origin each, with a non-finite point and points at exactly the max range.
      for (std::size_t first = 0; first < segments.size();) {
        const Eigen::Vector3f origin = segments[first].first;
        std::vector<Eigen::Vector3f> points;
        for (; first < segments.size() && segments[first].first == origin; ++first)
          points.push_back(segments[first].second);
        points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f);
        if (max_range > 0) points.push_back(origin + Eigen::Vector3f(float(max_range), 0.f, 0.f));
        KeyCollector collector;
        RayCounters counters;
        trace_points(origin, points, params, collector, counters);
        UpdateList updates;
        collector.extract_sorted(updates);
        std::size_t ray_keys = 0;
        ASSERT_TRUE(updates == reference_updates(origin, points, resolution, max_range, ray_keys))
            << "origin " << origin.transpose() << ", resolution " << resolution << ", max range " << max_range;
        EXPECT_EQ(counters.ray_steps, ray_keys);  // counted from the walk's last key, not a step at a time
        EXPECT_EQ(counters.non_finite_points, 1u);
      }
    }
  }
}

}  // namespace
}  // namespace octoray::detail
