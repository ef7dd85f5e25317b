// SPDX-License-Identifier: BSD-3-Clause
// The premises of stage 3, checked against liboctomap rather than believed: a scan's
// unique updates give the same tree in any order, and the thread count changes nothing.
#include "support/octomap_oracle.hpp"
#include "support/scratch_dir.hpp"

#include "core/serial_stage.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

namespace octoray {
namespace {

std::vector<Scan> ouster_scans() {
  return test::load_graph_as_graph2tree(test::test_data_dir() + "/ouster-os1-128/scans.graph");
}

TEST(BatchUpdate, ShuffledUpdateOrderGivesInsertPointCloudsTree) {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  const auto scans = ouster_scans();
  const auto inserted = test::octomap_map(scans, config);

  auto shuffled = test::make_octomap_tree(config);
  auto stage = detail::make_serial_stage(detail::make_traversal_params(config.resolution_m, config.max_range_m));
  detail::ScanUpdates updates;
  std::mt19937 rng(11);
  for (const Scan& scan : scans) {
    stage->compute(scan, updates);
    detail::UpdateList order = updates.updates;
    std::shuffle(order.begin(), order.end(), rng);
    for (detail::VoxelUpdate u : order) {
      const Key key = key_from_morton(u >> 1);
      shuffled->updateNode(octomap::OcTreeKey(key.x, key.y, key.z), (u & 1) != 0, false);
    }
  }
  EXPECT_TRUE(*shuffled == *inserted);
  EXPECT_EQ(test::octomap_ot_bytes(*shuffled), test::octomap_ot_bytes(*inserted));
}

TEST(BatchUpdate, ThreadCountDoesNotChangeTheTree) {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  const auto scans = ouster_scans();
  std::vector<Octree> trees;
  for (int threads : {1, 2, 8}) {
    Mapper mapper(config, MapperOptions{Backend::tbb, threads});
    for (const Scan& scan : scans) mapper.insert(scan);
    trees.push_back(mapper.tree());
  }
  EXPECT_TRUE(trees[0] == trees[1]);
  EXPECT_TRUE(trees[0] == trees[2]);
}

TEST(OctreeFiles, ReadingWhatWeWroteGivesTheSameTreeAndBytes) {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  Mapper mapper(config, MapperOptions{Backend::tbb, 0});
  for (const Scan& scan : ouster_scans()) mapper.insert(scan);
  // A folder of this test's own: parallel runs (other builds too) share the temp folder.
  const test::ScratchDir dir;
  const auto ot = dir / "roundtrip.ot", bt = dir / "roundtrip.bt";
  write_ot(mapper.tree(), ot);
  write_bt(mapper.tree(), bt);
  const Octree from_ot = read_tree(ot, mapper.tree().params());
  EXPECT_TRUE(from_ot == mapper.tree());
  // A .bt read back is what OctoMap reads from it, and writes the same bytes again.
  const Octree from_bt = read_tree(bt, mapper.tree().params());
  octomap::OcTree octomap_bt(0.2);
  ASSERT_TRUE(octomap_bt.readBinary(bt.string()));
  EXPECT_EQ(test::octomap_ot_bytes(*from_bt.to_octomap()), test::octomap_ot_bytes(octomap_bt));
  const auto bt_again = dir / "roundtrip_again.bt";
  write_bt(from_bt, bt_again);
  EXPECT_EQ(test::read_file_bytes(bt_again.string()), test::read_file_bytes(bt.string()));
}

TEST(OctreeFiles, CorruptFilesAreRefusedNamingTheFile) {
  MapConfig config;
  config.resolution_m = 0.5;
  Mapper mapper(config, MapperOptions{Backend::serial, 0});
  Scan scan;
  scan.points_world = {{1.0f, 2.0f, 0.5f}, {-3.0f, 1.0f, 0.2f}};
  mapper.insert(scan);
  const test::ScratchDir dir;
  for (const char* extension : {".ot", ".bt"}) {
    const auto good = dir / (std::string("corrupt_good") + extension);
    write_tree(mapper.tree(), good);
    const std::string bytes = test::read_file_bytes(good.string());
    const auto bad = dir / (std::string("corrupt") + extension);
    for (std::size_t keep : {bytes.size() - 1, bytes.size() - 7, std::size_t{40}, std::size_t{0}}) {
      { std::ofstream(bad, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep)); }
      try {
        read_tree(bad, mapper.tree().params());
        ADD_FAILURE() << "truncated to " << keep << " bytes was accepted";
      } catch (const IoError& error) {
        EXPECT_NE(std::string(error.what()).find(bad.string()), std::string::npos) << error.what();
      }
    }
  }
}

TEST(OctreeFiles, UnwritablePathLeavesNothingBehind) {
  Octree tree(0.1, to_log_odds(MapConfig{}));
  EXPECT_THROW(write_tree(tree, "/nonexistent-dir/out.bt"), IoError);
  const test::ScratchDir dir;
  EXPECT_THROW(write_tree(tree, dir / "out.xyz"), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace octoray
