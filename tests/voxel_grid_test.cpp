// SPDX-License-Identifier: BSD-3-Clause
// The dense voxel grid: every voxel equals the octree's finest-level value at its key for
// the same scans, on every backend; bounds, the memory limit and the .npy file.
#include "support/backend_test.hpp"
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>
#include <octoray/voxel_grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace octoray {
namespace {

const std::string kOusterGraph = std::string(OCTORAY_TEST_DATA_DIR) + "/ouster-os1-128/scans.graph";

MapConfig ouster_config() {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 10.0;
  return config;
}

/// The three Ouster scans twice: six updates of a voxel reach the clamping bounds.
std::vector<Scan> ouster_scans() {
  std::vector<Scan> scans;
  const auto source = open_scan_source(kOusterGraph);
  while (auto scan = source->next()) scans.push_back(std::move(*scan));
  const std::size_t once = scans.size();
  for (std::size_t i = 0; i < once; ++i) scans.push_back(scans[i]);
  return scans;
}

/// Voxels compared and how many were known; fails on the first voxel that differs.
std::pair<std::size_t, std::size_t> expect_grid_equals_tree(const VoxelGrid& grid, const Octree& tree) {
  std::size_t compared = 0, known = 0, clamped = 0;
  const KeyBox& box = grid.box();
  for (int x = box.min.x; x <= box.max.x; ++x)
    for (int y = box.min.y; y <= box.max.y; ++y)
      for (int z = box.min.z; z <= box.max.z; ++z) {
        const Key key{uint16_t(x), uint16_t(y), uint16_t(z)};
        const auto node = tree.search(key);
        const auto value = grid.log_odds(key);
        ++compared;
        if (!node) {
          if (value) ADD_FAILURE() << "voxel " << x << " " << y << " " << z << " known only in the grid";
          if (value) return {compared, known};
          continue;
        }
        ++known;
        clamped += node->log_odds == tree.params().clamp_max || node->log_odds == tree.params().clamp_min;
        if (!value || std::memcmp(&*value, &node->log_odds, sizeof(float)) != 0) {
          ADD_FAILURE() << "voxel " << x << " " << y << " " << z << ": grid "
                        << (value ? std::to_string(*value) : "unknown") << ", tree " << node->log_odds;
          return {compared, known};
        }
      }
  EXPECT_GT(clamped, 0u) << "no voxel reached a clamping bound: the bounds go untested";
  return {compared, known};
}

class VoxelGridBackends : public test::BackendTest {};

TEST_P(VoxelGridBackends, VoxelsEqualTheOctreesFinestLeaves) {
  const MapConfig config = ouster_config();
  MapperOptions options;
  options.backend = GetParam();
  const std::vector<Scan> scans = ouster_scans();
  KeyBoxBuilder bounds(config.resolution_m, config.max_range_m);
  for (const Scan& scan : scans) bounds.add(scan);
  ASSERT_TRUE(bounds.box());
  // The scans' own box (every voxel a ray can reach) and a box cutting through the map.
  // The serial tree: every backend's tree is that one (exactness_test), and building it
  // once keeps the slow lavapipe run short.
  static const Octree reference_tree = [&] {
    Mapper mapper(config, MapperOptions{Backend::serial});
    for (const Scan& scan : scans) mapper.insert(scan);
    return mapper.tree();
  }();
  const Key centre = *reference_tree.coord_to_key(Eigen::Vector3d(0.0, 0.0, 0.0));
  const KeyBox cut{Key{uint16_t(centre.x - 40), uint16_t(centre.y - 7), uint16_t(centre.z - 10)},
                   Key{uint16_t(centre.x + 25), uint16_t(centre.y + 60), uint16_t(centre.z + 12)}};
  // The scans' box by a VoxelGridMapper; the cut box attached to a Mapper of this backend.
  VoxelGridMapper grid_mapper(config, *bounds.box(), options);
  for (const Scan& scan : scans) grid_mapper.insert(scan);
  VoxelGrid attached(config.resolution_m, to_log_odds(config), cut);
  Mapper mapper(config, options);
  mapper.attach(attached);
  for (const Scan& scan : scans) mapper.insert(scan);
  ASSERT_TRUE(mapper.tree() == reference_tree);
  for (const VoxelGrid* grid : {&grid_mapper.grid(), static_cast<const VoxelGrid*>(&attached)}) {
    const auto [compared, known] = expect_grid_equals_tree(*grid, reference_tree);
    EXPECT_EQ(compared, VoxelGrid::bytes_for(grid->box()) / sizeof(float));
    EXPECT_GT(known, compared / 100);
  }
  VoxelGrid coarser(2 * config.resolution_m, to_log_odds(config), cut);
  EXPECT_THROW(mapper.attach(coarser), std::invalid_argument);
  // Every leaf of the tree lies inside the scans' box.
  const auto tree_bounds = reference_tree.metric_bounds();
  const Eigen::Vector3d inside = Eigen::Vector3d::Constant(config.resolution_m / 2);
  const auto low = reference_tree.coord_to_key(tree_bounds->min_m + inside);
  const auto high = reference_tree.coord_to_key(tree_bounds->max_m - inside);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GE((*low)[axis], bounds.box()->min[axis]);
    EXPECT_LE((*high)[axis], bounds.box()->max[axis]);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, VoxelGridBackends, ::testing::ValuesIn(all_backends()), test::backend_name);

TEST(VoxelGrid, BadBoundsAndTooLargeForMemory) {
  const LogOddsParams params = to_log_odds(MapConfig{});
  EXPECT_THROW(VoxelGrid(0.1, params, KeyBox{Key{10, 0, 0}, Key{9, 5, 5}}), std::invalid_argument);
  // The whole key range: 2^48 voxels, 1 PB.
  try {
    VoxelGrid grid(0.1, params, KeyBox{});
    ADD_FAILURE() << "a 1 PB grid was made";
  } catch (const std::length_error& error) {
    EXPECT_NE(std::string(error.what()).find("65536 x 65536 x 65536 voxels of 0.1 m needs 1.13e+06 GB"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(VoxelGrid(0.1, params, KeyBox{Key{0, 0, 0}, Key{99, 99, 99}}, 3'999'999), std::length_error);
  EXPECT_NO_THROW(VoxelGrid(0.1, params, KeyBox{Key{0, 0, 0}, Key{99, 99, 99}}, 4'000'000));
  MapConfig with_bbx;
  with_bbx.bbx = BoundingBox{};
  EXPECT_THROW(VoxelGridMapper(with_bbx, KeyBox{Key{0, 0, 0}, Key{1, 1, 1}}), InvalidConfig);
}

TEST(VoxelGrid, UpdateRuleAndNpyFile) {
  const MapConfig config;
  const LogOddsParams params = to_log_odds(config);
  VoxelGrid grid(config.resolution_m, params, KeyBox{Key{100, 200, 300}, Key{102, 201, 300}});
  EXPECT_EQ(grid.shape(), (std::array<std::size_t, 3>{3, 2, 1}));
  const Key key{101, 201, 300};
  EXPECT_FALSE(grid.log_odds(key));
  EXPECT_FALSE(grid.log_odds(Key{99, 201, 300}));
  grid.update(key, true);
  EXPECT_EQ(*grid.log_odds(key), params.hit);
  for (int i = 0; i < 10; ++i) grid.update(key, true);
  EXPECT_EQ(*grid.log_odds(key), params.clamp_max);
  grid.update(key, false);
  EXPECT_EQ(*grid.log_odds(key), params.clamp_max + params.miss);

  test::ScratchDir dir;
  grid.write_npy(dir / "grid.npy");
  std::ifstream in(dir / "grid.npy", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header_length = uint8_t(bytes[8]) | (uint8_t(bytes[9]) << 8);
  EXPECT_EQ((10 + header_length) % 64, 0u);
  const std::string header = bytes.substr(10, header_length);
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2, 1), }", 0), 0u) << header;
  EXPECT_EQ(header.back(), '\n');
  ASSERT_EQ(bytes.size(), 10 + header_length + 6 * sizeof(float));
  std::vector<float> values(6);
  std::memcpy(values.data(), bytes.data() + 10 + header_length, bytes.size() - 10 - header_length);
  for (std::size_t i = 0; i < values.size(); ++i) {
    // (x, y, z) = (1, 1, 0) from the min corner: index (1 * 2 + 1) * 1 + 0 = 3.
    if (i == 3) EXPECT_EQ(values[i], params.clamp_max + params.miss);
    else EXPECT_TRUE(std::isnan(values[i])) << i;
  }
}

}  // namespace
}  // namespace octoray
