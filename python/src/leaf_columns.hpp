// SPDX-License-Identifier: BSD-3-Clause
// Leaves of a tree as columns, for the arrays Tree.leaves returns.
#pragma once

#include <octoray/octree.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace octoray::python {

/// @brief Which leaves: those overlapping the box (either corner may be open) down to
/// `max_depth` (1 to 16), as OcTree::begin_leafs_bbx.
struct LeafQuery {
  std::optional<Eigen::Vector3d> min_m;
  std::optional<Eigen::Vector3d> max_m;
  int max_depth = kTreeDepth;
};

struct LeafColumns {
  std::vector<double> centres_m;  ///< x y z a leaf
  std::vector<double> sizes_m;
  std::vector<float> log_odds;
  std::vector<uint8_t> depths;
};

/// @brief The leaves `query` selects, in pre-order (child 0 first).
LeafColumns collect_leaves(const Octree& tree, const LeafQuery& query);

}  // namespace octoray::python
