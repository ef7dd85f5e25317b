// SPDX-License-Identifier: BSD-3-Clause
// The 2.5D height map against a direct computation of each cell's mean height.
#include "support/scratch_dir.hpp"

#include <octoray/height_map.hpp>
#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

namespace octoray {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

struct Sum {
  double sum_m = 0.0;
  uint32_t count = 0;
};
using DirectMap = std::map<std::pair<long, long>, Sum>;

/// Each cell's points summed the plain way: floor of the coordinate times 1 / resolution.
void add_directly(DirectMap& cells, const Scan& scan, double resolution_m, double max_range_m) {
  for (const Eigen::Vector3f& p : scan.points_world) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    const float dx = p.x() - scan.origin_world.x(), dy = p.y() - scan.origin_world.y(),
                dz = p.z() - scan.origin_world.z();
    if (max_range_m >= 0 && float(std::sqrt(double(dx * dx + dy * dy + dz * dz))) > max_range_m) continue;
    Sum& cell = cells[{long(std::floor(p.x() * (1.0 / resolution_m))), long(std::floor(p.y() * (1.0 / resolution_m)))}];
    cell.sum_m += p.z();
    ++cell.count;
  }
}

void expect_equal(const HeightMap& map, const DirectMap& direct) {
  ASSERT_EQ(map.cell_count(), direct.size());
  std::size_t visited = 0;
  map.for_each_cell([&](CellIndex c, const HeightCell& cell) {
    ++visited;
    const auto found = direct.find({c.x, c.y});
    ASSERT_NE(found, direct.end()) << c.x << " " << c.y;
    EXPECT_EQ(cell.point_count, found->second.count);
    EXPECT_EQ(cell.mean_m, found->second.sum_m / found->second.count) << c.x << " " << c.y;
  });
  EXPECT_EQ(visited, direct.size());
  for (const auto& [index, sum] : direct) {
    const auto cell = map.cell(CellIndex{int32_t(index.first), int32_t(index.second)});
    ASSERT_TRUE(cell);
    EXPECT_EQ(cell->mean_m, sum.sum_m / sum.count);
  }
}

TEST(HeightMap, MeansOfTheOusterScansEqualADirectComputation) {
  for (const double max_range_m : {-1.0, 20.0}) {
    SCOPED_TRACE(max_range_m);
    HeightMap map(0.2, max_range_m);
    DirectMap direct;
    const auto source = open_scan_source(kOusterGraph);
    int scans = 0;
    while (const auto scan = source->next()) {
      map.insert(*scan);
      add_directly(direct, *scan, 0.2, max_range_m);
      ++scans;
    }
    ASSERT_GT(scans, 1);
    EXPECT_GT(direct.size(), 10000u);
    expect_equal(map, direct);
  }
}

TEST(HeightMap, NegativeCellsNanPointsAndUnknownCells) {
  HeightMap map(0.5);
  Scan scan;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scan.points_world = {{-0.1f, -0.1f, 1.0f}, {-0.4f, -0.3f, 2.0f}, {nan, 0.0f, 5.0f}, {0.1f, 0.1f, -3.0f},
                       {0.2f, 0.3f, nan}};
  map.insert(scan);
  EXPECT_EQ(map.cell_count(), 2u);
  ASSERT_TRUE(map.at(-0.2, -0.2));
  EXPECT_EQ(map.at(-0.2, -0.2)->mean_m, 1.5);
  EXPECT_EQ(map.at(-0.2, -0.2)->point_count, 2u);
  EXPECT_EQ(map.at(0.3, 0.3)->mean_m, -3.0);
  EXPECT_FALSE(map.at(0.7, 0.3));
  const auto bounds = map.cell_bounds();
  ASSERT_TRUE(bounds);
  EXPECT_EQ(bounds->first, (CellIndex{-1, -1}));
  EXPECT_EQ(bounds->second, (CellIndex{0, 0}));
  EXPECT_THROW(HeightMap(0.0), std::invalid_argument);
  EXPECT_THROW(HeightMap(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(HeightMap(0.1, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(HeightMap, PngIsOnePixelACell) {
  test::ScratchDir dir;
  HeightMap map(1.0);
  Scan scan;
  scan.points_world = {{0.5f, 0.5f, 0.0f}, {4.5f, 2.5f, 1.0f}};
  map.insert(scan);
  const auto path = dir / "height.png";
  write_height_png(map, path);
  std::ifstream in(path, std::ios::binary);
  unsigned char bytes[24] = {};
  in.read(reinterpret_cast<char*>(bytes), sizeof bytes);
  // IHDR: width and height, big endian, at bytes 16 and 20.
  EXPECT_EQ((bytes[16] << 24) | (bytes[17] << 16) | (bytes[18] << 8) | bytes[19], 5);
  EXPECT_EQ((bytes[20] << 24) | (bytes[21] << 16) | (bytes[22] << 8) | bytes[23], 3);
  EXPECT_THROW(write_height_png(HeightMap(1.0), dir / "empty.png"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.png"));
}

}  // namespace
}  // namespace octoray
