// SPDX-License-Identifier: BSD-3-Clause
// The Kalman elevation map against a direct computation of each cell's fusion, and its
// enumeration, bounds and files.
#include "support/scratch_dir.hpp"

#include <octoray/elevation.hpp>
#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>

namespace octoray {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

/// Each cell's Kalman fusion in information form, in double: the fused variance is
/// 1 / sum(1 / v) and the mean sum(z / v) times it, whatever the order of the measurements.
struct Information {
  double inverse_variance = 0.0, weighted_z = 0.0;
  std::size_t count = 0;
};
using DirectMap = std::map<std::pair<long, long>, Information>;

void add_directly(DirectMap& cells, std::span<const Measurement> measurements, double resolution_m) {
  for (const Measurement& m : measurements) {
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.z_m) || !(m.variance_m2 > 0)) continue;
    const double inverse = 1.0 / resolution_m;
    Information& cell = cells[{long(std::floor(m.x_m * inverse)), long(std::floor(m.y_m * inverse))}];
    cell.inverse_variance += 1.0 / m.variance_m2;
    cell.weighted_z += m.z_m / double(m.variance_m2);
    ++cell.count;
  }
}

/// The map's floats against the direct doubles: each Kalman step rounds to float, so they
/// agree to a few float epsilons a step, relative to the variance (and to the heights'
/// spread for the mean).
void expect_equal(const ElevationMap& map, const DirectMap& direct, double mean_tolerance_m) {
  ASSERT_EQ(map.cell_count(), direct.size());
  std::size_t visited = 0;
  map.for_each_cell([&](CellIndex c, const ElevationCell& cell) {
    ++visited;
    const auto found = direct.find({c.x, c.y});
    ASSERT_NE(found, direct.end()) << c.x << " " << c.y;
    const double variance = 1.0 / found->second.inverse_variance;
    EXPECT_NEAR(cell.variance_m2, variance, variance * 1e-6 * double(found->second.count)) << c.x << " " << c.y;
    EXPECT_NEAR(cell.mean_m, found->second.weighted_z * variance, mean_tolerance_m) << c.x << " " << c.y;
    const auto looked_up = map.cell(c);
    ASSERT_TRUE(looked_up);
    EXPECT_EQ(std::memcmp(&*looked_up, &cell, sizeof cell), 0);
  });
  EXPECT_EQ(visited, direct.size());
}

TEST(ElevationMapCells, SmallInputEqualsADirectKalmanFusionPerCell) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Measurement> measurements = {
      {0.05f, 0.05f, 1.0f, 0.01f},  {0.07f, 0.02f, 1.2f, 0.04f},  {0.01f, 0.09f, 0.9f, 0.01f},  // cell (0, 0)
      {-0.05f, 0.05f, 2.0f, 0.02f}, {-0.01f, 0.01f, 3.0f, 0.02f},                             // cell (-1, 0)
      {3.25f, -2.05f, -0.5f, 0.09f},                                                         // cell (32, -21)
      {nan, 0.0f, 5.0f, 0.01f},     {0.0f, 0.0f, 7.0f, 0.0f},                                 // not usable
  };
  ElevationMap map(0.1);
  map.insert(measurements, MlsBackend::serial);
  DirectMap direct;
  add_directly(direct, measurements, 0.1);
  ASSERT_EQ(direct.size(), 3u);
  expect_equal(map, direct, 2e-6);
  // By hand: cell (-1, 0) fuses 2 and 3 with equal variances into 2.5 with half of it.
  EXPECT_FLOAT_EQ(map.at(-0.03, 0.03)->mean_m, 2.5f);
  EXPECT_FLOAT_EQ(map.at(-0.03, 0.03)->variance_m2, 0.01f);
  const auto bounds = map.cell_bounds();
  ASSERT_TRUE(bounds);
  EXPECT_EQ(bounds->first, (CellIndex{-1, -21}));
  EXPECT_EQ(bounds->second, (CellIndex{32, 0}));
  EXPECT_FALSE(ElevationMap(0.1).cell_bounds());
}

TEST(ElevationMapCells, OusterScansEqualADirectKalmanFusionPerCell) {
  MlsConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  ElevationMap map(config.resolution_m);
  DirectMap direct;
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) {
    const auto measurements = to_measurements(*scan, config);
    map.insert(measurements);
    add_directly(direct, measurements, config.resolution_m);
  }
  EXPECT_GT(direct.size(), 10000u);
  // A cell's heights span up to its surface's slope over 0.2 m; 1 mm is far above rounding.
  expect_equal(map, direct, 1e-3);
}

TEST(ElevationMapCells, NpyHoldsMeanAndVarianceOverTheBounds) {
  test::ScratchDir dir;
  ElevationMap map(0.5);
  const std::vector<Measurement> measurements = {{0.2f, 0.2f, 1.0f, 0.01f}, {2.2f, 0.7f, -1.0f, 0.04f}};
  map.insert(measurements);
  const auto path = dir / "elevation.npy";
  write_elevation_npy(map, path);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 10u);
  const std::size_t header_length = uint8_t(bytes[8]) | (uint8_t(bytes[9]) << 8);
  EXPECT_NE(bytes.find("'shape': (5, 2, 2)"), std::string::npos) << bytes.substr(10, header_length);
  ASSERT_EQ(bytes.size(), 10 + header_length + 5 * 2 * 2 * sizeof(float));
  float values[20];
  std::memcpy(values, bytes.data() + 10 + header_length, sizeof values);
  const auto at = [&](int i, int j, int layer) { return values[(i * 2 + j) * 2 + layer]; };
  EXPECT_EQ(at(0, 0, 0), 1.0f);
  EXPECT_EQ(at(0, 0, 1), 0.01f);
  EXPECT_EQ(at(4, 1, 0), -1.0f);
  EXPECT_EQ(at(4, 1, 1), 0.04f);
  for (const auto [i, j] : {std::pair{0, 1}, {1, 0}, {3, 1}, {4, 0}}) {
    EXPECT_TRUE(std::isnan(at(i, j, 0))) << i << " " << j;
    EXPECT_TRUE(std::isnan(at(i, j, 1))) << i << " " << j;
  }
  EXPECT_THROW(write_elevation_npy(ElevationMap(0.5), dir / "empty.npy"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.npy"));
}

TEST(ElevationMapCells, PngIsOnePixelACell) {
  test::ScratchDir dir;
  ElevationMap map(1.0);
  const std::vector<Measurement> measurements = {{0.5f, 0.5f, 0.0f, 0.01f}, {4.5f, 2.5f, 1.0f, 0.01f}};
  map.insert(measurements);
  const auto path = dir / "elevation.png";
  write_elevation_png(map, path);
  std::ifstream in(path, std::ios::binary);
  unsigned char bytes[24] = {};
  in.read(reinterpret_cast<char*>(bytes), sizeof bytes);
  // IHDR: width and height, big endian, at bytes 16 and 20.
  EXPECT_EQ((bytes[16] << 24) | (bytes[17] << 16) | (bytes[18] << 8) | bytes[19], 5);
  EXPECT_EQ((bytes[20] << 24) | (bytes[21] << 16) | (bytes[22] << 8) | bytes[23], 3);
  EXPECT_THROW(write_elevation_png(ElevationMap(1.0), dir / "empty.png"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.png"));
}

}  // namespace
}  // namespace octoray
