// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mls.hpp>
#include <octoray/octree.hpp>

namespace octoray {

MlsMap mls_from_octree(const Octree& tree, MlsConfig config) {
  config.resolution_m = tree.resolution_m();
  // A voxel's centre is the unbiased estimate of a surface somewhere inside it; a uniform
  // height over one voxel has variance resolution^2 / 12.
  const auto variance = static_cast<float>(config.resolution_m * config.resolution_m / 12.0);
  std::vector<Measurement> voxels;
  tree.for_each_leaf([&](const Leaf& leaf) {
    if (!tree.is_occupied(leaf.log_odds)) return;
    const int size = 1 << (kTreeDepth - leaf.depth);  // a pruned leaf covers size^3 voxels
    for (int dz = 0; dz < size; ++dz) {
      const auto z = static_cast<float>(key_to_coord(static_cast<uint16_t>(leaf.key.z + dz), config.resolution_m));
      for (int dy = 0; dy < size; ++dy) {
        const auto y = static_cast<float>(key_to_coord(static_cast<uint16_t>(leaf.key.y + dy), config.resolution_m));
        for (int dx = 0; dx < size; ++dx) {
          const auto x = static_cast<float>(key_to_coord(static_cast<uint16_t>(leaf.key.x + dx), config.resolution_m));
          voxels.push_back(Measurement{x, y, z, variance});
        }
      }
    }
  });
  return MlsMap::from_cloud(voxels, config);
}

}  // namespace octoray
