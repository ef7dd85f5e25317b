// SPDX-License-Identifier: BSD-3-Clause
// VoxelGrid::write_vdb of a build without OpenVDB: it says so, naming the file.
#include <octoray/io.hpp>
#include <octoray/voxel_grid.hpp>

namespace octoray {

std::string VoxelGrid::vdb_unavailable() {
  return "this octoray was built without OpenVDB (Debian: libopenvdb-dev, then configure again); write the grid as "
         ".npy";
}

void VoxelGrid::write_vdb(const std::filesystem::path& path) const {
  throw IoError(path.string() + ": " + vdb_unavailable());
}

}  // namespace octoray
