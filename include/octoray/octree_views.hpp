// SPDX-License-Identifier: BSD-3-Clause
// An octree looked at one depth at a time (OctoMap's multi-resolution queries): its voxels
// as points, as OctoMap's octree2pointcloud lists them, and pictures of a horizontal slice
// or of the view from above, one pixel a node of the chosen depth.
#pragma once

#include <octoray/octree.hpp>

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace octoray {

/// @brief Which leaves voxel_centres keeps.
enum class VoxelSelection { occupied, free };

/// @brief Centres (float, as octree2pointcloud's point3d) of the leaves of
/// leaves(max_depth) that are occupied or free, in pre-order. A node at `max_depth` counts
/// as a leaf with its own value (the max of its children); a pruned leaf above it is one
/// point at its own centre, as octree2pointcloud does. Throws std::invalid_argument for a
/// depth outside 1..16.
std::vector<Eigen::Vector3f> voxel_centres(const Octree& tree, int max_depth, VoxelSelection selection);

/// @brief Writes points as binary little-endian PLY (float x y z), through a temporary.
/// `comment` goes into the header (one line).
void write_points_ply(std::span<const Eigen::Vector3f> points, const std::filesystem::path& path,
                      const std::string& comment);

/// @brief What write_octree_png shows. North (+y) is up, +x to the right.
struct OctreeView {
  int depth = kTreeDepth;  ///< one pixel a node of this depth (1..16), edge node_size_m(depth)
  /// A horizontal slice through this height, metres: occupied black, free white, unknown
  /// grey. Nothing: the view from above, each column coloured by the height of its highest
  /// occupied node's top face (blue low to red high), free-only columns white, unknown grey.
  std::optional<double> slice_z_m;
};

/// @brief Renders the tree's metric bounds at `view.depth` as an RGB PNG, through a
/// temporary. Throws IoError (naming `path`) for an empty tree, a slice outside the key
/// range or an image of more than 2^28 pixels; std::invalid_argument for a bad depth.
void write_octree_png(const Octree& tree, const std::filesystem::path& path, const OctreeView& view);

}  // namespace octoray
