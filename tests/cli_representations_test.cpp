// SPDX-License-Identifier: BSD-3-Clause
// `octoray map --points --height --grid`: one pass over the scans writes every
// representation asked for, each equal to what the library builds; bad ones write nothing.
#include "support/cli_expect.hpp"
#include "support/cli_runner.hpp"

#include <octoray/height_map.hpp>
#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace octoray::test {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(CliRepresentations, OnePassWritesEveryRepresentation) {
  ScratchDir dir;
  const CommandResult result =
      run_octoray({"map", kOusterGraph, "-o", dir / "map.ot", "--resolution", "0.2", "--max-range", "30",
                   "--backend", "tbb", "--points", dir / "points.ply", "--height", dir / "height.png",
                   "--height-resolution", "0.5", "--grid", dir / "grid.npy", "--grid-bounds", "-5", "-4", "-1", "6",
                   "3", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("points: " + (dir / "points.ply") + ": "), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("height: " + (dir / "height.png") + ": "), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("grid: " + (dir / "grid.npy") + ": 56 x 36 x 16 voxels of 0.2 m from (-5, -4, -1) m"),
            std::string::npos)
      << result.out;

  // The points: every finite point within 30 m, in order.
  std::string expected_points;
  std::size_t expected_count = 0;
  HeightMap height(0.5, 30.0);
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) {
    height.insert(*scan);
    for (const auto& p : scan->points_world) {
      if (!p.allFinite() || float(std::sqrt(double((p - scan->origin_world).squaredNorm()))) > 30.0f) continue;
      expected_points.append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
      ++expected_count;
    }
  }
  const std::string ply = file_bytes(dir / "points.ply");
  const std::string count_line = "element vertex " + std::to_string(expected_count) + "\n";
  EXPECT_NE(ply.find(count_line), std::string::npos);
  const std::size_t body = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.substr(body), expected_points);

  // The height map's picture: one pixel a cell of the library's map.
  const std::string png = file_bytes(dir / "height.png");
  ASSERT_GT(png.size(), 24u);
  const auto bounds = *height.cell_bounds();
  const auto be32 = [&](std::size_t at) {
    return (uint32_t(uint8_t(png[at])) << 24) | (uint32_t(uint8_t(png[at + 1])) << 16) |
           (uint32_t(uint8_t(png[at + 2])) << 8) | uint8_t(png[at + 3]);
  };
  EXPECT_EQ(be32(16), uint32_t(bounds.second.x - bounds.first.x + 1));
  EXPECT_EQ(be32(20), uint32_t(bounds.second.y - bounds.first.y + 1));

  // The grid: each voxel the value of the octree written in the same run.
  const Octree tree = read_tree(dir / "map.ot", to_log_odds(MapConfig{}));
  const std::string npy = file_bytes(dir / "grid.npy");
  const std::size_t header_length = uint8_t(npy[8]) | (uint8_t(npy[9]) << 8);
  ASSERT_EQ(npy.size(), 10 + header_length + 56 * 36 * 16 * sizeof(float));
  const Key low = *tree.coord_to_key(Eigen::Vector3d(-5, -4, -1));
  std::size_t known = 0;
  for (int x = 0; x < 56; ++x)
    for (int y = 0; y < 36; ++y)
      for (int z = 0; z < 16; ++z) {
        float value;
        std::memcpy(&value, npy.data() + 10 + header_length + (((x * 36) + y) * 16 + z) * sizeof(float), sizeof value);
        const auto node = tree.search(Key{uint16_t(low.x + x), uint16_t(low.y + y), uint16_t(low.z + z)});
        ASSERT_EQ(bool(node), !std::isnan(value)) << x << " " << y << " " << z;
        if (node) EXPECT_EQ(value, node->log_odds) << x << " " << y << " " << z;
        known += bool(node);
      }
  EXPECT_GT(known, 1000u);
}

TEST(CliRepresentations, BadGridOrOutputsAreOneLineAndNoFile) {
  ScratchDir dir;
  const std::set<std::string> before = files_in(dir.path());
  const std::vector<std::string> map = {"map", kOusterGraph, "-o", dir / "map.bt", "--resolution", "0.2"};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = map;
    args.insert(args.end(), more.begin(), more.end());
    return run_octoray(args);
  };
  expect_refused(with({"--grid", dir / "g.npy", "--grid-bounds", "-7000", "0", "0", "1", "1", "1"}), 2,
                 "octoray: --grid-bounds -7000 0 0 1 1 1: outside the key range (+-6553.6 m");
  expect_refused(with({"--grid", dir / "g.npy", "--grid-bounds", "1", "0", "0", "0", "1", "1"}), 2,
                 "octoray: --grid-bounds 1 0 0 0 1 1: min above max on x");
  expect_refused(with({"--grid", dir / "g.npy", "--grid-bounds", "-6000", "-6000", "-6000", "6000", "6000", "6000"}),
                 2, "octoray: --grid: a grid of 60001 x 60001 x 60001 voxels of 0.2 m needs");
  expect_refused(with({"--grid", dir / "g.txt"}), 2, "octoray: " + (dir / "g.txt") + ": unknown output extension");
  expect_refused(with({"--points", dir / "p.ply", "--points-voxel", "-1"}), 2, "octoray: --points-voxel");
  expect_refused(with({"--height", dir / "h.png", "--height-resolution", "0"}), 2, "octoray: --height-resolution");
  expect_refused(with({"--points", dir / "p.ply", "--checkpoint-every", "1"}), 2,
                 "octoray: --mls, --points, --height and --grid cannot be combined");
  EXPECT_EQ(files_in(dir.path()), before);
}

}  // namespace
}  // namespace octoray::test
