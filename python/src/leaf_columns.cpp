// SPDX-License-Identifier: BSD-3-Clause
#include "leaf_columns.hpp"

#include <array>
#include <cmath>

namespace octoray::python {
namespace {

struct KeyBox {
  std::array<int, 3> min{0, 0, 0};
  std::array<int, 3> max{65535, 65535, 65535};
};

// OcTree::keyToCoord(key, depth) of one axis.
double key_to_coord(uint16_t key, int depth, double resolution_m) {
  if (depth == 0) return 0.0;
  if (depth == kTreeDepth) return octoray::key_to_coord(key, resolution_m);
  const double node_size_m = resolution_m * static_cast<double>(1 << (kTreeDepth - depth));
  return (std::floor((static_cast<double>(key) - kTreeMaxVal) / static_cast<double>(1 << (kTreeDepth - depth))) + 0.5) *
         node_size_m;
}

}  // namespace

LeafColumns collect_leaves(const Octree& tree, const LeafQuery& query) {
  LeafColumns columns;
  const auto root = tree.root();
  if (!root) return columns;
  KeyBox box;
  const double inverse_resolution = 1.0 / tree.resolution_m();
  for (int axis = 0; axis < 3; ++axis) {
    // As OctoMap: a corner outside the key range selects nothing.
    if (query.min_m) {
      const auto key = coord_to_key((*query.min_m)[axis], inverse_resolution);
      if (!key) return columns;
      box.min[axis] = *key;
    }
    if (query.max_m) {
      const auto key = coord_to_key((*query.max_m)[axis], inverse_resolution);
      if (!key) return columns;
      box.max[axis] = *key;
    }
  }

  struct Entry {
    NodeRef node;
    std::array<int, 3> key;  // centre key, as OctoMap's iterators carry it
    int depth;
  };
  std::vector<Entry> stack{{*root, {kTreeMaxVal, kTreeMaxVal, kTreeMaxVal}, 0}};
  while (!stack.empty()) {
    const Entry entry = stack.back();
    stack.pop_back();
    if (entry.depth == query.max_depth || !tree.has_children(entry.node)) {
      for (int axis = 0; axis < 3; ++axis)
        columns.centres_m.push_back(key_to_coord(static_cast<uint16_t>(entry.key[axis]), entry.depth, tree.resolution_m()));
      columns.sizes_m.push_back(tree.resolution_m() * static_cast<double>(1 << (kTreeDepth - entry.depth)));
      columns.log_odds.push_back(tree.log_odds(entry.node));
      columns.depths.push_back(static_cast<uint8_t>(entry.depth));
      continue;
    }
    // OctoMap's computeChildKey and its bbx overlap test (upper face touching min counts).
    const int offset = kTreeMaxVal >> (entry.depth + 1);
    for (int child = 7; child >= 0; --child) {  // pushed in reverse: child 0 comes out first
      if (!tree.child_exists(entry.node, child)) continue;
      Entry next{tree.child(entry.node, child), entry.key, entry.depth + 1};
      bool overlaps = true;
      for (int axis = 0; axis < 3; ++axis) {
        next.key[axis] += (child & (1 << axis)) ? offset : -offset - (offset ? 0 : 1);
        overlaps = overlaps && box.min[axis] <= next.key[axis] + offset && box.max[axis] >= next.key[axis] - offset;
      }
      if (overlaps) stack.push_back(next);
    }
  }
  return columns;
}

}  // namespace octoray::python
