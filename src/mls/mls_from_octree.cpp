// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mls.hpp>
#include <octoray/octree.hpp>

#include "io/input_file.hpp"
#include "io/scan_memory.hpp"

#include <stdexcept>
#include <string>

namespace octoray {

MlsMap mls_from_octree(const Octree& tree, MlsConfig config) {
  config.resolution_m = tree.resolution_m();
  // A voxel's centre is the unbiased estimate of a surface somewhere inside it; a uniform
  // height over one voxel has variance resolution^2 / 12.
  const auto variance = static_cast<float>(config.resolution_m * config.resolution_m / 12.0);
  // A pruned leaf near the root covers up to 2^45 voxels: a .bt of a few bytes could ask for
  // petabytes. Counted first, refused when the measurements would not fit in memory.
  std::uint64_t voxel_count = 0;
  tree.for_each_leaf([&](const Leaf& leaf) {
    if (tree.is_occupied(leaf.log_odds)) voxel_count += std::uint64_t{1} << (3 * (kTreeDepth - leaf.depth));
  });
  if (voxel_count > detail::physical_memory_bytes() / sizeof(Measurement))
    throw std::length_error("its occupied leaves cover " + std::to_string(voxel_count) + " voxels, " +
                            detail::readable_bytes(voxel_count * sizeof(Measurement)) +
                            " as measurements, more than the memory of this machine");
  std::vector<Measurement> voxels;
  voxels.reserve(voxel_count);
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
