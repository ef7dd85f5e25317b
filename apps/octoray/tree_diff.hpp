// SPDX-License-Identifier: BSD-3-Clause
// Where two octrees differ: the first differing node in pre-order and how many differ.
#pragma once

#include <octoray/octree.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace octoray::cli {

/// One side of a node that differs: absent, or its value and whether it has children.
struct DiffSide {
  bool exists = false;
  float log_odds = 0.0f;
  uint8_t child_mask = 0;
};

struct FirstDifference {
  int depth = 0;
  Key key;  ///< at the finest level; the low 16 - depth bits are zero
  DiffSide a, b;
};

struct TreeDiff {
  std::optional<FirstDifference> first;  ///< nothing when the two trees agree node for node
  std::size_t differing_nodes = 0;       ///< in both, with a different value or children
  std::size_t only_in_a = 0;             ///< nodes, counting whole subtrees
  std::size_t only_in_b = 0;
};

/// Walks both trees in pre-order together; they must have the same resolution.
TreeDiff diff_trees(const Octree& a, const Octree& b);

/// Centre of the node at `depth` with `key`, in metres, as OcTree::keyToCoord(key, depth).
double node_centre_m(uint16_t key, int depth, double resolution_m);

}  // namespace octoray::cli
