// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mls.hpp>

namespace octoray {

std::optional<Patch> surface_under(const MlsMap& map, double x_m, double y_m, double z_m) {
  std::optional<Patch> surface;
  for (const Patch& patch : map.patches_at(x_m, y_m)) {
    if (patch.mean_m <= z_m) surface = patch;
  }
  return surface;
}

bool robot_fits(const MlsMap& map, double x_m, double y_m, double z_m, double height_m) {
  if (!surface_under(map, x_m, y_m, z_m)) return false;
  for (const Patch& patch : map.patches_at(x_m, y_m)) {
    if (patch.mean_m > z_m && patch.bottom_m() <= z_m + height_m) return false;
  }
  return true;
}

}  // namespace octoray
