// SPDX-License-Identifier: BSD-3-Clause
#include "support/mls_scenes.hpp"

#include <octoray/elevation.hpp>

#include <gtest/gtest.h>

#include <cstring>

namespace octoray {
namespace {

TEST(ElevationMap, SlopeHeightsAndRangeGrowingVariance) {
  test::SceneBuilder scene(Eigen::Vector3f(0.0f, 0.0f, 1.5f));
  scene.surface(0, 20, -2, 2, [](float x, float) { return 0.2f * x; });
  const MlsConfig config;
  ElevationMap map(config.resolution_m);
  map.insert(to_measurements(scene.scan(), config));
  EXPECT_EQ(map.cell_count(), 200u * 40u);
  for (double x = 0.05; x < 20; x += 1.0) {
    const auto cell = map.at(x, 0.05);
    ASSERT_TRUE(cell);
    EXPECT_NEAR(cell->mean_m, 0.2 * x, 0.006) << x;
  }
  // Same number of points per cell, farther from the sensor: less certain.
  EXPECT_LT(map.at(2.05, 0.05)->variance_m2, map.at(10.05, 0.05)->variance_m2);
  EXPECT_LT(map.at(10.05, 0.05)->variance_m2, map.at(19.05, 0.05)->variance_m2);
  EXPECT_FALSE(map.at(-0.05, 0.05));
}

TEST(ElevationMap, ParallelEqualsSerialBitwise) {
  const auto scene = test::bridge_scene();
  ElevationMap serial, parallel;
  const auto measurements = scene.shuffled(MlsConfig{}, 3);
  serial.insert(measurements, MlsBackend::serial);
  parallel.insert(measurements, MlsBackend::parallel);
  ASSERT_EQ(serial.cell_count(), parallel.cell_count());
  for (double x = -4.95; x < 5; x += 0.1) {
    for (double y = -4.95; y < 5; y += 0.1) {
      const auto a = serial.at(x, y), b = parallel.at(x, y);
      ASSERT_TRUE(a && b);
      EXPECT_EQ(std::memcmp(&*a, &*b, sizeof(ElevationCell)), 0);
    }
  }
}

TEST(ExtendedElevation, ClassesFromTheSameMeasurements) {
  auto scene = test::bridge_scene();          // deck underside at 2.7 m
  scene.wall(4.05f, -5, 5, 0.0f, 2.0f);
  const MlsConfig config{.robot_height_m = 1.5};
  MlsMap map(config);
  map.insert(scene.scan());
  const ExtendedCell under = extended_cell(map, map.cell_of(0.05, 1.05));
  EXPECT_EQ(under.cell_class, ExtendedClass::gap);
  EXPECT_NEAR(under.height_m, 0.0, 0.01);
  EXPECT_EQ(extended_cell(map, map.cell_of(0.05, 1.05), 3.0).cell_class, ExtendedClass::vertical);
  EXPECT_EQ(extended_cell(map, map.cell_of(4.05, 1.05)).cell_class, ExtendedClass::vertical);
  const ExtendedCell open = extended_cell(map, map.cell_of(2.55, 1.05));
  EXPECT_EQ(open.cell_class, ExtendedClass::seen_from_above);
  EXPECT_NEAR(open.height_m, 0.0, 0.01);
  EXPECT_EQ(extended_cell(map, map.cell_of(50, 50)).cell_class, ExtendedClass::unknown);
}

}  // namespace
}  // namespace octoray
