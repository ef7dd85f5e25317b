// SPDX-License-Identifier: BSD-3-Clause
// The dense voxel grid written as .vdb and read back with OpenVDB: each known voxel an
// active voxel with the grid's log-odds at the octree's key minus 32768, mapped by the
// file's transform to the voxel's centre; unknown voxels inactive.
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>
#include <octoray/voxel_grid.hpp>

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstring>

namespace octoray {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

openvdb::FloatGrid::Ptr read_log_odds(const std::filesystem::path& path) {
  openvdb::initialize();
  openvdb::io::File file(path.string());
  file.open();
  const openvdb::GridBase::Ptr base = file.readGrid("log_odds");
  file.close();
  return openvdb::gridPtrCast<openvdb::FloatGrid>(base);
}

TEST(VoxelGridVdb, ReadBackWithOpenVdbGivesTheGridsValues) {
  ASSERT_EQ(VoxelGrid::vdb_unavailable(), "");
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 10.0;
  Mapper mapper(config, MapperOptions{Backend::serial});
  // A box across the sensor: negative and positive indices, known and unknown voxels.
  const double inverse = 1.0 / config.resolution_m;
  const auto key_at = [&](double x, double y, double z) {
    return Key{*coord_to_key(x, inverse), *coord_to_key(y, inverse), *coord_to_key(z, inverse)};
  };
  KeyBox box;
  box.min = key_at(-6.0, -4.0, -1.5);
  box.max = key_at(5.0, 3.0, 2.0);
  VoxelGrid grid(config.resolution_m, to_log_odds(config), box);
  mapper.attach(grid);
  const auto source = open_scan_source(kOusterGraph);
  while (const auto scan = source->next()) mapper.insert(*scan);

  test::ScratchDir dir;
  grid.write_vdb(dir / "grid.vdb");
  const openvdb::FloatGrid::Ptr read = read_log_odds(dir / "grid.vdb");
  ASSERT_TRUE(read);
  EXPECT_EQ(read->background(), 0.0f);
  std::size_t known = 0;
  for (int x = box.min.x; x <= box.max.x; ++x)
    for (int y = box.min.y; y <= box.max.y; ++y)
      for (int z = box.min.z; z <= box.max.z; ++z) {
        const Key key{uint16_t(x), uint16_t(y), uint16_t(z)};
        const openvdb::Coord index(x - kTreeMaxVal, y - kTreeMaxVal, z - kTreeMaxVal);
        const auto value = grid.log_odds(key);
        ASSERT_EQ(read->tree().isValueOn(index), bool(value)) << x << " " << y << " " << z;
        if (!value) continue;
        const float stored = read->tree().getValue(index);
        ASSERT_EQ(std::memcmp(&stored, &*value, sizeof(float)), 0) << x << " " << y << " " << z;
        ++known;
      }
  EXPECT_GT(known, 10000u);
  EXPECT_EQ(read->activeVoxelCount(), known);
  // The transform maps an index to the octree's voxel centre.
  const Octree& tree = mapper.tree();
  for (const Key key : {box.min, box.max, Key{32768, 32767, 32768}}) {
    const openvdb::Vec3d world =
        read->transform().indexToWorld(openvdb::Coord(key.x - kTreeMaxVal, key.y - kTreeMaxVal, key.z - kTreeMaxVal));
    const Eigen::Vector3d centre = tree.key_to_coord(key);
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(world[axis], centre[axis], 1e-9) << axis;
  }
}

}  // namespace
}  // namespace octoray
