// SPDX-License-Identifier: BSD-3-Clause
// The .bt writer reads writeBinary's max-likelihood, pruned tree off the original tree
// without copying it, so its subtle cases are checked against liboctomap on trees built
// for them: pruned leaves whose log-odds differ but whose max-likelihood values agree, and
// prune() stopping at the first depth where nothing collapses.
#include "support/octomap_oracle.hpp"
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <vector>

namespace octoray {
namespace {

/// Aligned cubes of 1-8 voxels, each set to one of a few log-odds (two of them occupied,
/// two free), with holes: OctoMap prunes equal cubes on insertion, so the tree holds
/// pruned leaves of different values at several depths.
void add_blocks(octomap::OcTree& tree, std::mt19937& rng, int offset) {
  const float values[] = {-1.5f, -0.25f, 0.5f, 2.0f};
  const int region = 32;  // voxels a side
  for (int cube = 0; cube < 160; ++cube) {
    const int edge = 1 << (rng() % 4);
    const int x0 = (static_cast<int>(rng() % region) / edge) * edge;
    const int y0 = (static_cast<int>(rng() % region) / edge) * edge;
    const int z0 = (static_cast<int>(rng() % region) / edge) * edge;
    const float value = values[rng() % 4];
    for (int x = x0; x < x0 + edge; ++x)
      for (int y = y0; y < y0 + edge; ++y)
        for (int z = z0; z < z0 + edge; ++z) {
          const octomap::OcTreeKey key(static_cast<uint16_t>(32768 + offset + x),
                                       static_cast<uint16_t>(32768 + offset + y),
                                       static_cast<uint16_t>(32768 + offset + z));
          tree.setNodeValue(key, value);
        }
  }
}

/// Several such regions, `offsets` voxels from the key range's centre: the writer walks
/// the subtrees below depth 3 in parallel, and far apart regions lie in different ones.
std::unique_ptr<octomap::OcTree> blocky_tree(unsigned seed, const std::vector<int>& offsets = {0}) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  std::mt19937 rng(seed);
  for (const int offset : offsets) add_blocks(*tree, rng, offset);
  return tree;
}

TEST(TreeWriter, BtAndOtBytesEqualOctoMapsOnBlockyTrees) {
  const test::ScratchDir dir;
  for (unsigned seed = 0; seed < 40; ++seed) {
    const auto reference = blocky_tree(seed);
    const Octree tree = Octree::from_octomap(*reference);
    EXPECT_EQ(tree.leaf_count(), reference->getNumLeafNodes()) << "seed " << seed;
    const auto bt = dir.path() / "t.bt", ot = dir.path() / "t.ot";
    write_bt(tree, bt);
    write_ot(tree, ot);
    EXPECT_TRUE(test::read_file_bytes(bt.string()) == test::octomap_bt_bytes(*reference)) << "seed " << seed;
    EXPECT_TRUE(test::read_file_bytes(ot.string()) == test::octomap_ot_bytes(*reference)) << "seed " << seed;
  }
}

TEST(TreeWriter, BtAndOtBytesEqualOctoMapsAcrossManySubtrees) {
  const test::ScratchDir dir;
  // Offsets on both sides of the centre and of the depth-3 borders (2^13 voxels apart).
  const std::vector<int> offsets = {-30000, -8200, -8180, -40, 0, 8170, 16384, 30000};
  for (unsigned seed = 0; seed < 6; ++seed) {
    const auto reference = blocky_tree(seed, offsets);
    const Octree tree = Octree::from_octomap(*reference);
    const auto bt = dir.path() / "t.bt", ot = dir.path() / "t.ot";
    write_bt(tree, bt);
    write_ot(tree, ot);
    EXPECT_TRUE(test::read_file_bytes(bt.string()) == test::octomap_bt_bytes(*reference)) << "seed " << seed;
    EXPECT_TRUE(test::read_file_bytes(ot.string()) == test::octomap_ot_bytes(*reference)) << "seed " << seed;
  }
}

TEST(TreeWriter, EmptyTreeAndSingleVoxel) {
  const test::ScratchDir dir;
  octomap::OcTree reference(0.2);
  const auto bt = dir.path() / "t.bt";
  write_bt(Octree::from_octomap(reference), bt);
  EXPECT_TRUE(test::read_file_bytes(bt.string()) == test::octomap_bt_bytes(reference));
  reference.updateNode(octomap::point3d(1.0f, 2.0f, 3.0f), true);
  write_bt(Octree::from_octomap(reference), bt);
  EXPECT_TRUE(test::read_file_bytes(bt.string()) == test::octomap_bt_bytes(reference));
}

}  // namespace
}  // namespace octoray
