// SPDX-License-Identifier: BSD-3-Clause
// `octoray map --points --height --grid --elevation --extended`: one pass over the scans
// writes every representation asked for, each equal to what the library builds; bad ones
// write nothing.
#include "support/cli_expect.hpp"
#include "support/cli_runner.hpp"

#include <octoray/elevation.hpp>
#include <octoray/height_map.hpp>
#include <octoray/io.hpp>
#include <octoray/voxel_grid.hpp>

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
                   "3", "2", "--elevation", dir / "elevation.png", "--elevation-resolution", "0.5", "--extended",
                   dir / "extended.png", "--mls", dir / "map.mls", "--mls-resolution", "0.5"});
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
  // The elevation map and the extended elevation map (MLS) see the same points in cells of
  // the same size: their pictures have the height map's size.
  for (const char* name : {"elevation.png", "extended.png"}) {
    EXPECT_EQ(file_bytes(dir / name).substr(16, 8), png.substr(16, 8)) << name;
    EXPECT_NE(result.out.find(std::string(name).substr(0, std::string(name).size() - 4) + ": " + (dir / name) + ": "),
              std::string::npos)
        << result.out;
  }
  const CommandResult render =
      run_octoray({"mls", "render", dir / "map.mls", "-o", dir / "rendered.png", "--layer", "extended"});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_EQ(file_bytes(dir / "rendered.png"), file_bytes(dir / "extended.png"));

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

TEST(CliRepresentations, ElevationNpyIsTheLibrarysKalmanMap) {
  ScratchDir dir;
  const CommandResult result = run_octoray({"map", kOusterGraph, "-o", dir / "map.bt", "--resolution", "0.4",
                                            "--max-range", "30", "--elevation", dir / "elevation.npy",
                                            "--elevation-resolution", "0.3"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  MlsConfig config;
  config.max_range_m = 30.0;
  ElevationMap expected(0.3);
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) expected.insert(to_measurements(*scan, config));
  const auto bounds = *expected.cell_bounds();
  const std::size_t nx = bounds.second.x - bounds.first.x + 1, ny = bounds.second.y - bounds.first.y + 1;
  EXPECT_NE(result.out.find("elevation: " + (dir / "elevation.npy") + ": " + std::to_string(expected.cell_count()) +
                            " cells of 0.3 m, " + std::to_string(nx) + " x " + std::to_string(ny) + " x 2"),
            std::string::npos)
      << result.out;
  const std::string npy = file_bytes(dir / "elevation.npy");
  const std::size_t header_length = uint8_t(npy[8]) | (uint8_t(npy[9]) << 8);
  ASSERT_EQ(npy.size(), 10 + header_length + nx * ny * 2 * sizeof(float));
  std::size_t known = 0;
  for (std::size_t i = 0; i < nx; ++i)
    for (std::size_t j = 0; j < ny; ++j) {
      float mean_variance[2];
      const std::size_t at = 10 + header_length + (i * ny + j) * 2 * sizeof(float);
      std::memcpy(mean_variance, npy.data() + at, sizeof mean_variance);
      const auto cell = expected.cell(CellIndex{bounds.first.x + int32_t(i), bounds.first.y + int32_t(j)});
      ASSERT_EQ(bool(cell), !std::isnan(mean_variance[0])) << i << " " << j;
      if (!cell) continue;
      EXPECT_EQ(mean_variance[0], cell->mean_m) << i << " " << j;
      EXPECT_EQ(mean_variance[1], cell->variance_m2) << i << " " << j;
      ++known;
    }
  EXPECT_EQ(known, expected.cell_count());
}

// What the .vdb holds is tests/voxel_grid_vdb_test.cpp's; here: written when OpenVDB was
// found, else refused before mapping.
TEST(CliRepresentations, GridAsVdbOnlyWithOpenVdb) {
  ScratchDir dir;
  const std::set<std::string> before = files_in(dir.path());
  const CommandResult result =
      run_octoray({"map", kOusterGraph, "-o", dir / "map.bt", "--resolution", "0.2", "--max-range", "10", "--grid",
                   dir / "grid.vdb", "--grid-bounds", "-5", "-4", "-1", "6", "3", "2"});
  if (!VoxelGrid::vdb_unavailable().empty()) {
    expect_refused(result, 2, "octoray: --grid " + (dir / "grid.vdb") + ": this octoray was built without OpenVDB");
    EXPECT_EQ(files_in(dir.path()), before);
    return;
  }
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("grid: " + (dir / "grid.vdb") + ": 56 x 36 x 16 voxels of 0.2 m from (-5, -4, -1) m"),
            std::string::npos)
      << result.out;
  EXPECT_EQ(file_bytes(dir / "grid.vdb").substr(0, 4), std::string(" BDV"));  // OpenVDB's magic, little endian
}

// OpenVDB is a module loaded for the first .vdb: one that cannot be loaded refuses the
// .vdb before mapping, naming the module, as a build without OpenVDB does.
TEST(CliRepresentations, GridAsVdbWithoutItsModuleIsRefused) {
  if (!VoxelGrid::vdb_unavailable().empty()) GTEST_SKIP() << "built without OpenVDB";
  ScratchDir dir;
  const std::set<std::string> before = files_in(dir.path());
  const std::string missing = dir / "no-such-module.so";
  setenv("OCTORAY_VDB_MODULE", missing.c_str(), 1);
  const CommandResult result = run_octoray({"map", kOusterGraph, "-o", dir / "map.bt", "--resolution", "0.2",
                                            "--grid", dir / "grid.vdb", "--grid-bounds", "-5", "-4", "-1", "6", "3", "2"});
  unsetenv("OCTORAY_VDB_MODULE");
  expect_refused(result, 2,
                 "octoray: --grid " + (dir / "grid.vdb") + ": the OpenVDB writer module could not be loaded (" + missing);
  EXPECT_EQ(files_in(dir.path()), before);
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
  expect_refused(with({"--elevation", dir / "e.png", "--elevation-resolution", "0"}), 2,
                 "octoray: --elevation-resolution");
  expect_refused(with({"--elevation", dir / "e.png", "--elevation-resolution", "nan"}), 2,
                 "octoray: --elevation-resolution");
  expect_refused(with({"--elevation", dir / "e.tif"}), 2, "octoray: " + (dir / "e.tif") + ": unknown output extension");
  expect_refused(with({"--extended", dir / "x.npy"}), 2, "octoray: " + (dir / "x.npy") + ": unknown output extension");
  expect_refused(with({"--extended", dir / "x.png", "--robot-height", "-1"}), 2, "octoray: --robot-height");
  expect_refused(with({"--points", dir / "p.ply", "--checkpoint-every", "1"}), 2,
                 "octoray: --mls, --extended, --elevation, --points, --height and --grid cannot be combined");
  expect_refused(with({"--elevation", dir / "e.npy", "--checkpoint-every", "1"}), 2,
                 "octoray: --mls, --extended, --elevation, --points, --height and --grid cannot be combined");
  EXPECT_EQ(files_in(dir.path()), before);
}

}  // namespace
}  // namespace octoray::test
