// SPDX-License-Identifier: BSD-3-Clause
// The dense voxel grid as OpenVDB's .vdb, for the tools that read it (vdb_view, Houdini,
// Blender). Built only when OpenVDB is found; OpenVDB's types stay in this file.
#include "io/atomic_file.hpp"

#include <octoray/io.hpp>
#include <octoray/voxel_grid.hpp>

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cmath>
#include <exception>
#include <ostream>

namespace octoray {

bool VoxelGrid::vdb_supported() { return true; }

void VoxelGrid::write_vdb(const std::filesystem::path& path) const {
  openvdb::initialize();  // registers the grid types; later calls return at once
  const openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("log_odds");
  const openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(resolution_m_);
  transform->postTranslate(openvdb::Vec3d(0.5 * resolution_m_));
  grid->setTransform(transform);
  openvdb::FloatGrid::Accessor voxels = grid->getAccessor();
  const int x0 = int(box_.min.x) - kTreeMaxVal, y0 = int(box_.min.y) - kTreeMaxVal, z0 = int(box_.min.z) - kTreeMaxVal;
  std::size_t at = 0;
  for (std::size_t x = 0; x < shape_[0]; ++x)
    for (std::size_t y = 0; y < shape_[1]; ++y)
      for (std::size_t z = 0; z < shape_[2]; ++z, ++at)
        if (!std::isnan(values_[at]))
          voxels.setValue(openvdb::Coord(x0 + int(x), y0 + int(y), z0 + int(z)), values_[at]);
  detail::write_atomically(path, [&](std::ostream& out) {
    try {
      openvdb::io::Stream(out).write(openvdb::GridCPtrVec{grid});
    } catch (const openvdb::Exception& error) {
      throw IoError(path.string() + ": OpenVDB: " + error.what());
    }
  });
}

}  // namespace octoray
