// SPDX-License-Identifier: BSD-3-Clause
#include "leaf_columns.hpp"

namespace octoray::python {

LeafColumns collect_leaves(const Octree& tree, const LeafQuery& query) {
  LeafColumns columns;
  KeyBox box;  // an open corner: the edge of the key range
  // As OctoMap: a corner outside the key range selects nothing.
  if (query.min_m) {
    const auto key = tree.coord_to_key(*query.min_m);
    if (!key) return columns;
    box.min = *key;
  }
  if (query.max_m) {
    const auto key = tree.coord_to_key(*query.max_m);
    if (!key) return columns;
    box.max = *key;
  }
  for (const LeafView& leaf : tree.leaves_in(box, query.max_depth)) {
    columns.centres_m.insert(columns.centres_m.end(), leaf.center_m.data(), leaf.center_m.data() + 3);
    columns.sizes_m.push_back(leaf.size_m);
    columns.log_odds.push_back(leaf.log_odds);
    columns.depths.push_back(static_cast<uint8_t>(leaf.depth));
  }
  return columns;
}

}  // namespace octoray::python
