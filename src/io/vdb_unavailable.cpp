// SPDX-License-Identifier: BSD-3-Clause
// VoxelGrid::write_vdb of a build without OpenVDB: it says so, naming the file.
#include <octoray/io.hpp>
#include <octoray/voxel_grid.hpp>

namespace octoray {

bool VoxelGrid::vdb_supported() { return false; }

void VoxelGrid::write_vdb(const std::filesystem::path& path) const {
  throw IoError(path.string() + ": this octoray was built without OpenVDB (Debian: libopenvdb-dev, then configure "
                "again); write the grid as .npy");
}

}  // namespace octoray
