// SPDX-License-Identifier: BSD-3-Clause
// liboctoray_vdb.so: the dense voxel grid as OpenVDB's .vdb, for the tools that read it
// (vdb_view, Houdini, Blender). OpenVDB's types stay in this module (see vdb_module.hpp).
#include "io/vdb_module.hpp"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cmath>

extern "C" __attribute__((visibility("default"))) bool octoray_write_vdb_v1(const octoray::detail::VdbGridView& view,
                                                                           std::ostream& out, std::string& error) {
  try {
    openvdb::initialize();  // registers the grid types; later calls return at once
    const openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("log_odds");
    const openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(view.resolution_m);
    transform->postTranslate(openvdb::Vec3d(0.5 * view.resolution_m));
    grid->setTransform(transform);
    openvdb::FloatGrid::Accessor voxels = grid->getAccessor();
    const auto [x0, y0, z0] = view.first_index;
    std::size_t at = 0;
    for (std::size_t x = 0; x < view.shape[0]; ++x)
      for (std::size_t y = 0; y < view.shape[1]; ++y)
        for (std::size_t z = 0; z < view.shape[2]; ++z, ++at)
          if (!std::isnan(view.values[at]))
            voxels.setValue(openvdb::Coord(x0 + int(x), y0 + int(y), z0 + int(z)), view.values[at]);
    openvdb::io::Stream(out).write(openvdb::GridCPtrVec{grid});
    return true;
  } catch (const std::exception& failure) {
    error = std::string("OpenVDB: ") + failure.what();
    return false;
  }
}
