// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"
#include "io/view_depth.hpp"

#include <octoray/octree_views.hpp>

#include <ostream>

namespace octoray {

std::vector<Eigen::Vector3f> voxel_centres(const Octree& tree, int max_depth, VoxelSelection selection) {
  detail::check_view_depth(max_depth);
  const bool want_occupied = selection == VoxelSelection::occupied;
  std::vector<Eigen::Vector3f> centres;
  for (const LeafView& leaf : tree.leaves(max_depth))
    if (tree.is_occupied(leaf.log_odds) == want_occupied) centres.push_back(leaf.center_m.cast<float>());
  return centres;
}

void write_points_ply(std::span<const Eigen::Vector3f> points, const std::filesystem::path& path,
                      const std::string& comment) {
  detail::write_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment " << comment << "\nelement vertex " << points.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    // Eigen::Vector3f is three packed floats, the PLY record itself (x86-64 is little endian).
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
    out.write(reinterpret_cast<const char*>(points.data()), static_cast<std::streamsize>(points.size_bytes()));
  });
}

}  // namespace octoray
