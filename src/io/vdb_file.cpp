// SPDX-License-Identifier: BSD-3-Clause
// VoxelGrid::write_vdb of a build with OpenVDB: loads the writer module (vdb_module.hpp)
// on the first call and hands it the grid. Where the module is: $OCTORAY_VDB_MODULE, else
// the build tree's, else the installed one.
#include "io/atomic_file.hpp"
#include "io/vdb_module.hpp"

#include <octoray/io.hpp>
#include <octoray/voxel_grid.hpp>

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace octoray {

namespace {

struct LoadedModule {
  detail::WriteVdbFunction write = nullptr;
  std::string failure;  // why it could not be loaded, per place tried
};

LoadedModule load_module() {
  std::vector<std::string> places;
  if (const char* chosen = std::getenv("OCTORAY_VDB_MODULE"); chosen != nullptr && *chosen != '\0')
    places.emplace_back(chosen);
  else
    places = {OCTORAY_VDB_MODULE_BUILD_PATH, OCTORAY_VDB_MODULE_INSTALL_PATH};
  LoadedModule module;
  for (const std::string& place : places) {
    void* handle = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      module.failure += std::string(module.failure.empty() ? "" : "; ") + dlerror();
      continue;
    }
    // Kept loaded for the process: OpenVDB registers its types once.
    module.write = reinterpret_cast<detail::WriteVdbFunction>(dlsym(handle, detail::kWriteVdbSymbol));
    if (module.write != nullptr) return module;
    module.failure += (module.failure.empty() ? "" : "; ") + place + " has no " + detail::kWriteVdbSymbol;
    dlclose(handle);
  }
  return module;
}

const LoadedModule& vdb_module() {
  static const LoadedModule module = load_module();
  return module;
}

}  // namespace

std::string VoxelGrid::vdb_unavailable() {
  const LoadedModule& module = vdb_module();
  if (module.write != nullptr) return {};
  return "the OpenVDB writer module could not be loaded (" + module.failure +
         "); set OCTORAY_VDB_MODULE to liboctoray_vdb.so, or write the grid as .npy";
}

void VoxelGrid::write_vdb(const std::filesystem::path& path) const {
  const LoadedModule& module = vdb_module();
  if (module.write == nullptr) throw IoError(path.string() + ": " + vdb_unavailable());
  const detail::VdbGridView view{resolution_m_,
                                 {int(box_.min.x) - kTreeMaxVal, int(box_.min.y) - kTreeMaxVal,
                                  int(box_.min.z) - kTreeMaxVal},
                                 shape_,
                                 values_.data()};
  detail::write_atomically(path, [&](std::ostream& out) {
    std::string error;
    if (!module.write(view, out, error)) throw IoError(path.string() + ": " + error);
  });
}

}  // namespace octoray
