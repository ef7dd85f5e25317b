// SPDX-License-Identifier: BSD-3-Clause
// The data section of a .bt file, computed from the tree as it is: OctoMap's writeBinary
// converts a tree to max-likelihood and prunes it first; this reads that converted, pruned
// tree's shape off the original in two walks, without building the copy.
#pragma once

#include <octoray/octree.hpp>

#include <cstddef>
#include <vector>

namespace octoray::detail {

struct BinaryTreeBody {
  std::size_t node_count = 0;  ///< nodes of the max-likelihood, pruned tree (the header's size)
  std::vector<char> bytes;     ///< 2 bytes per inner node, in pre-order
};

BinaryTreeBody binary_tree_body(const Octree& tree);

}  // namespace octoray::detail
