// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/mls.hpp>

#include <string_view>

namespace octoray {

/// @brief Class of a patch for a ground robot (Triebel et al. 2006).
enum class PatchClass : uint8_t { traversable, non_traversable, vertical };

std::string_view to_string(PatchClass patch_class);

/// @brief Traversability thresholds, with the paper's values.
struct TraversabilityConfig {
  double step_m = 0.10;     ///< a neighbour patch this close in height supports the patch
  int min_neighbours = 5;   ///< of the 8 neighbour cells
};

/// @brief Class of patch `index` of `cell`: vertical when it has depth; a horizontal
/// patch is traversable when at least min_neighbours of its 8 neighbour cells hold a
/// patch whose top lies within step_m of its height, else non-traversable.
PatchClass classify_patch(const MlsMap& map, CellIndex cell, std::size_t index,
                          const TraversabilityConfig& config = {});

}  // namespace octoray
