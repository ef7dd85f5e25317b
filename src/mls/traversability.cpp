// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/traversability.hpp>

#include <cmath>

namespace octoray {

std::string_view to_string(PatchClass patch_class) {
  switch (patch_class) {
    case PatchClass::traversable: return "traversable";
    case PatchClass::non_traversable: return "non-traversable";
    case PatchClass::vertical: return "vertical";
  }
  return "?";
}

PatchClass classify_patch(const MlsMap& map, CellIndex cell, std::size_t index,
                          const TraversabilityConfig& config) {
  const Patch& patch = map.patches(cell)[index];
  if (patch.vertical()) return PatchClass::vertical;
  int supported = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      for (const Patch& neighbour : map.patches(CellIndex{cell.x + dx, cell.y + dy})) {
        if (std::abs(double(neighbour.mean_m) - patch.mean_m) <= config.step_m) {
          ++supported;
          break;
        }
      }
    }
  }
  return supported >= config.min_neighbours ? PatchClass::traversable : PatchClass::non_traversable;
}

}  // namespace octoray
