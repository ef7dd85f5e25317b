// SPDX-License-Identifier: BSD-3-Clause
#include "support/mls_scenes.hpp"

#include <octoray/mls.hpp>
#include <octoray/traversability.hpp>

#include <gtest/gtest.h>

namespace octoray {
namespace {

using test::SceneBuilder;

MlsMap incremental(const SceneBuilder& scene, MlsBackend backend = MlsBackend::parallel) {
  MlsMap map;
  map.insert(scene.scan(), backend);
  return map;
}

TEST(MlsUpdate, EmptyCellTakesTheMeasurement) {
  MlsMap map;
  const Measurement m{0.05f, 0.05f, 1.25f, 0.01f};
  map.insert(std::span(&m, 1));
  ASSERT_EQ(map.patches_at(0.05, 0.05).size(), 1u);
  EXPECT_EQ(map.patches_at(0.05, 0.05)[0], (Patch{1.25f, 0.01f, 0.0f}));
  EXPECT_TRUE(map.patches_at(0.15, 0.05).empty());
  EXPECT_TRUE(map.patches_at(-1e6, 1e6).empty());
}

TEST(MlsUpdate, KalmanInsideTheGateShrinksVariance) {
  MlsMap map;
  const std::vector<Measurement> m = {{0, 0, 1.0f, 0.01f}, {0, 0, 1.1f, 0.01f}};
  map.insert(m, MlsBackend::serial);
  ASSERT_EQ(map.patches_at(0, 0).size(), 1u);
  EXPECT_FLOAT_EQ(map.patches_at(0, 0)[0].mean_m, 1.05f);
  EXPECT_FLOAT_EQ(map.patches_at(0, 0)[0].variance_m2, 0.005f);
}

// The documented merge rule: patches whose occupied intervals come within gap_m merge,
// becoming vertical over both; a height inside an occupied interval is dropped.
TEST(MlsUpdate, MergeRuleGrowsDepthAndDropsInside) {
  MlsMap map;
  const float v = 1e-4f;  // sigma 1 cm: every step below misses the 3-sigma gate
  auto add = [&](float z) {
    const Measurement m{0.05f, 0.05f, z, v};
    map.insert(std::span(&m, 1), MlsBackend::serial);
    return map.patches_at(0.05, 0.05);
  };
  add(0.0f);
  auto p = add(0.5f);  // 0.5 m apart < gap: one vertical patch [0, 0.5]
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], (Patch{0.5f, v, 0.5f}));
  p = add(2.0f);  // 1.5 m above: a second surface
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1], (Patch{2.0f, v, 0.0f}));
  p = add(1.4f);  // within the gap of both: all three become one patch [0, 2]
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], (Patch{2.0f, v, 2.0f}));
  p = add(1.0f);  // inside [0, 2]: dropped
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], (Patch{2.0f, v, 2.0f}));
  p = add(2.05f);  // just above the top, outside the gate: the top moves up
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].mean_m, 2.05f);
  EXPECT_FLOAT_EQ(p[0].depth_m, 2.05f);
}

TEST(MlsUpdate, CloseHeightsFuseHorizontally) {
  MlsMap map;
  const std::vector<Measurement> m = {{0, 0, 1.0f, 1e-4f}, {0, 0, 1.08f, 1e-4f}};
  map.insert(m, MlsBackend::serial);
  ASSERT_EQ(map.patches_at(0, 0).size(), 1u);
  EXPECT_FLOAT_EQ(map.patches_at(0, 0)[0].mean_m, 1.04f);
  EXPECT_EQ(map.patches_at(0, 0)[0].depth_m, 0.0f);
}

void expect_bridge(const MlsMap& map) {
  const auto under = map.patches_at(0.03, 2.03);
  ASSERT_EQ(under.size(), 2u);
  EXPECT_NEAR(under[0].mean_m, 0.0, 0.01);
  EXPECT_EQ(under[0].depth_m, 0.0f);
  EXPECT_NEAR(under[1].mean_m, 3.0, 0.01);
  EXPECT_NEAR(under[1].depth_m, 0.3, 0.02);
  const auto beside = map.patches_at(3.03, 2.03);
  ASSERT_EQ(beside.size(), 1u);
  EXPECT_NEAR(beside[0].mean_m, 0.0, 0.01);
  // Under the deck and on it a 1.5 m robot fits; at 2 m, under the deck, it does not.
  EXPECT_TRUE(robot_fits(map, 0.03, 2.03, under[0].mean_m, 1.5));
  EXPECT_TRUE(robot_fits(map, 0.03, 2.03, under[1].mean_m, 1.5));
  EXPECT_FALSE(robot_fits(map, 0.03, 2.03, 2.0, 1.5));
  EXPECT_FALSE(robot_fits(map, 0.03, 2.03, under[0].mean_m, 3.0));
  EXPECT_NEAR(surface_under(map, 0.03, 2.03, 2.5)->mean_m, 0.0, 0.01);
  EXPECT_NEAR(surface_under(map, 0.03, 2.03, 10.0)->mean_m, 3.0, 0.01);
  EXPECT_FALSE(surface_under(map, 0.03, 2.03, -1.0));
  const CellIndex cell = map.cell_of(0.03, 2.03);
  EXPECT_EQ(classify_patch(map, cell, 0), PatchClass::traversable);
  EXPECT_EQ(classify_patch(map, cell, 1), PatchClass::vertical);
}

TEST(MlsScene, BridgeIncremental) { expect_bridge(incremental(test::bridge_scene())); }

TEST(MlsScene, BridgeBatch) {
  const auto scene = test::bridge_scene();
  expect_bridge(MlsMap::from_cloud(to_measurements(scene.scan(), MlsConfig{}), MlsConfig{}));
}

TEST(MlsScene, WallIsOneVerticalPatch) {
  SceneBuilder scene;
  scene.plane(-3, 3, -3, 3, 0.0f);
  scene.wall(1.05f, -3, 3, 0.0f, 2.5f);
  const MlsMap map = incremental(scene);
  const auto wall = map.patches_at(1.05, 0.5);
  ASSERT_EQ(wall.size(), 1u);
  EXPECT_NEAR(wall[0].mean_m, 2.5, 0.01);
  EXPECT_NEAR(wall[0].depth_m, 2.5, 0.02);
  EXPECT_EQ(classify_patch(map, map.cell_of(1.05, 0.5), 0), PatchClass::vertical);
  // Ground beside the wall keeps 5 supporting neighbours of 8 (the other 3 are wall).
  EXPECT_EQ(classify_patch(map, map.cell_of(1.15, 0.5), 0), PatchClass::traversable);
  EXPECT_EQ(classify_patch(map, map.cell_of(2.05, 0.5), 0), PatchClass::traversable);
}

TEST(MlsScene, WindowGapSplitsTheWall) {
  SceneBuilder scene;
  scene.wall(0.05f, -2, 2, 0.0f, 1.0f);
  scene.wall(0.05f, -2, 2, 2.2f, 3.0f);
  const MlsMap map = incremental(scene);
  const auto column = map.patches_at(0.05, 0.05);
  ASSERT_EQ(column.size(), 2u);
  // Heights arrive bottom up here, so each top is a Kalman estimate lagging by < 3 sigma.
  EXPECT_NEAR(column[0].mean_m, 1.0, 0.03);
  EXPECT_NEAR(column[0].depth_m, 1.0, 0.05);
  EXPECT_NEAR(column[1].mean_m, 3.0, 0.03);
  EXPECT_NEAR(column[1].depth_m, 0.8, 0.05);
  EXPECT_EQ(MlsMap::from_cloud(to_measurements(scene.scan(), MlsConfig{}), MlsConfig{})
                .patches_at(0.05, 0.05).size(), 2u);
  EXPECT_TRUE(robot_fits(map, 0.05, 0.05, column[0].mean_m, 1.1));
  EXPECT_FALSE(robot_fits(map, 0.05, 0.05, column[0].mean_m, 1.3));
}

TEST(MlsScene, ParkingGarageWithRamp) {
  SceneBuilder scene(Eigen::Vector3f(5, 5, 1.5f));
  scene.plane(0, 10, 0, 10, 0.0f);    // ground floor
  scene.plane(0, 10, 0, 10, 2.7f);    // upper slab, seen from below
  scene.plane(0, 10, 0, 10, 3.0f);    // upper deck, seen from above
  scene.surface(10, 20, 0, 10, [](float x, float) { return 0.3f * (x - 10.0f); });  // ramp up to 3 m
  scene.plane(20, 25, 0, 10, 3.0f);   // top landing
  const MlsMap map = incremental(scene);
  const auto floors = map.patches_at(5.05, 5.05);
  ASSERT_EQ(floors.size(), 2u);
  EXPECT_NEAR(floors[0].mean_m, 0.0, 0.01);
  EXPECT_NEAR(floors[1].mean_m, 3.0, 0.01);
  EXPECT_TRUE(robot_fits(map, 5.05, 5.05, floors[0].mean_m, 2.0));
  EXPECT_TRUE(robot_fits(map, 5.05, 5.05, floors[1].mean_m, 2.0));
  const auto ramp = map.patches_at(15.05, 5.05);
  ASSERT_EQ(ramp.size(), 1u);
  EXPECT_NEAR(ramp[0].mean_m, 1.5, 0.03);
  EXPECT_EQ(ramp[0].depth_m, 0.0f);
  EXPECT_EQ(classify_patch(map, map.cell_of(15.05, 5.05), 0), PatchClass::traversable);
  EXPECT_EQ(classify_patch(map, map.cell_of(22.05, 5.05), 0), PatchClass::traversable);
}

TEST(MlsParallel, EqualsSerialBitwise) {
  auto scene = test::bridge_scene();
  scene.wall(4.05f, -5, 5, 0.0f, 2.0f);
  scene.wall(-4.05f, -5, 5, 0.0f, 1.0f);
  scene.wall(-4.05f, -5, 5, 2.1f, 2.8f);
  MlsMap serial, parallel;
  for (unsigned seed = 1; seed <= 3; ++seed) {  // shuffled orders exercise every rule path
    const auto measurements = scene.shuffled(MlsConfig{}, seed);
    serial.insert(measurements, MlsBackend::serial);
    parallel.insert(measurements, MlsBackend::parallel);
  }
  EXPECT_GT(serial.patch_count(), serial.cell_count());
  EXPECT_TRUE(serial == parallel);
  EXPECT_EQ(serial.memory_bytes() > 0, true);
  MlsMap changed = parallel;
  const Measurement m{0.03f, 2.03f, 1.5f, 1e-4f};
  changed.insert(std::span(&m, 1));
  EXPECT_FALSE(serial == changed);
}

TEST(MlsParallel, EqualsSerialForScansFarApartAndOfChangingSize) {
  // Points kilometres apart span more tiles than a dense table over their box would hold
  // (the grouping hashes them instead), and a large scan then a small one reuse buffers.
  std::vector<Measurement> far;
  for (int i = 0; i < 200; ++i) {
    const float x = (i % 2 == 0 ? -1.0f : 1.0f) * (5000.0f + 0.37f * static_cast<float>(i % 9));
    const float y = ((i / 2) % 2 == 0 ? -1.0f : 1.0f) * (5000.0f + 0.05f * static_cast<float>(i % 7));
    far.push_back(Measurement{x, y, 0.1f * static_cast<float>(i % 5), 1e-3f});
  }
  auto scene = test::bridge_scene();
  const auto large = scene.shuffled(MlsConfig{}, 4);
  const std::vector<Measurement> small(large.begin(), large.begin() + 100);
  MlsMap serial, parallel;
  for (const std::span<const Measurement> scan : {std::span<const Measurement>(far), std::span<const Measurement>(large),
                                                  std::span<const Measurement>(small)}) {
    serial.insert(scan, MlsBackend::serial);
    parallel.insert(scan, MlsBackend::parallel);
    EXPECT_TRUE(serial == parallel);
  }
  EXPECT_FALSE(parallel.patches_at(-5000.0, -5000.0).empty());
  EXPECT_FALSE(parallel.patches_at(5000.0 + 0.37, -5000.0 - 0.05).empty());
}

TEST(MlsMemory, GrowsWithAreaNotPoints) {
  SceneBuilder sparse, dense;
  sparse.plane(0, 10, 0, 10, 0.0f, 0.05f);
  dense.plane(0, 10, 0, 10, 0.0f, 0.0125f);
  const MlsMap a = incremental(sparse), b = incremental(dense);
  EXPECT_EQ(a.cell_count(), 10000u);
  EXPECT_EQ(b.cell_count(), 10000u);
  EXPECT_EQ(a.memory_bytes(), b.memory_bytes());
}

}  // namespace
}  // namespace octoray
