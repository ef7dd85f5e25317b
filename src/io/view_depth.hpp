// SPDX-License-Identifier: BSD-3-Clause
// The depth a view of an octree is taken at: 1 (the root's children) to 16 (the finest
// voxels). Unlike OctoMap's iterators, 0 is refused: a view at "0 = all" is a slip.
#pragma once

#include <octoray/key.hpp>

#include <stdexcept>
#include <string>

namespace octoray::detail {

inline void check_view_depth(int depth) {
  if (depth < 1 || depth > kTreeDepth)
    throw std::invalid_argument("depth must be 1 to 16 (got " + std::to_string(depth) + ")");
}

}  // namespace octoray::detail
