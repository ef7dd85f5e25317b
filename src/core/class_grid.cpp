// SPDX-License-Identifier: BSD-3-Clause
#include "core/class_grid.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include <tbb/parallel_for.h>

namespace octoray::detail {

/// Two walks over the tree: the brick box of its nodes, then the classes of its leaves.
struct ClassGrid::Builder {
  const OctreeStorage& storage;
  float occupied;
  ClassGrid& grid;
  std::array<uint32_t, 3> low{std::numeric_limits<uint32_t>::max(), std::numeric_limits<uint32_t>::max(),
                              std::numeric_limits<uint32_t>::max()};
  std::array<uint32_t, 3> high{0, 0, 0};  ///< last brick, included

  using Corner = std::array<uint32_t, 3>;  ///< the node's lowest key

  static Corner child_corner(const Corner& corner, int depth, int child) {
    const uint32_t half = 1u << (kTreeDepth - depth - 1);
    return {corner[0] + ((child & 1) ? half : 0), corner[1] + ((child & 2) ? half : 0), corner[2] + ((child & 4) ? half : 0)};
  }

  /// Widens the box by the bricks of a node at depth <= kBrickDepth.
  void cover(NodeRef ref, int depth, const Corner& corner) {
    if (depth == kBrickDepth || !storage.has_children(ref)) {
      const uint32_t bricks = depth >= kBrickDepth ? 1u : 1u << (kBrickDepth - depth);
      for (int axis = 0; axis < 3; ++axis) {
        low[axis] = std::min(low[axis], corner[axis] >> kBrickShift);
        high[axis] = std::max(high[axis], (corner[axis] >> kBrickShift) + bricks - 1);
      }
      return;
    }
    const uint8_t mask = storage.child_mask(ref);
    for (int child = 0; child < 8; ++child)
      if ((mask >> child) & 1) cover(storage.child(ref, child), depth + 1, child_corner(corner, depth, child));
  }

  VoxelClass class_of(NodeRef ref) const {
    return storage.node(ref).log_odds >= occupied ? VoxelClass::occupied : VoxelClass::free;
  }

  uint32_t& entry(uint32_t bx, uint32_t by, uint32_t bz) {
    return grid.table_[(static_cast<std::size_t>(bz - grid.min_[2]) * grid.size_[1] + (by - grid.min_[1])) * grid.size_[0] +
                       (bx - grid.min_[0])];
  }

  /// Writes the classes of the subtree at `ref`, its mixed bricks into `mixed` (their
  /// table entries kFirstMixed + (part << kPartShift) + index in `mixed`); `brick` is the
  /// mixed brick of its depth-13 ancestor (when depth > 13). Voxels of no node keep
  /// `unknown` (0).
  void fill(NodeRef ref, int depth, const Corner& corner, std::vector<uint64_t>& mixed, uint32_t part, uint32_t brick) {
    const bool leaf = !storage.has_children(ref);
    if (leaf && depth <= kBrickDepth) {
      const uint32_t bricks = 1u << (kBrickDepth - depth);
      const auto value = static_cast<uint32_t>(class_of(ref));
      const uint32_t bx = corner[0] >> kBrickShift, by = corner[1] >> kBrickShift, bz = corner[2] >> kBrickShift;
      for (uint32_t z = bz; z < bz + bricks; ++z)
        for (uint32_t y = by; y < by + bricks; ++y)
          for (uint32_t x = bx; x < bx + bricks; ++x) entry(x, y, z) = value;
      return;
    }
    if (leaf) {
      const uint32_t edge = 1u << (kTreeDepth - depth);
      const auto value = static_cast<uint64_t>(class_of(ref));
      uint64_t* words = mixed.data() + static_cast<std::size_t>(brick) * kWordsPerBrick;
      for (uint32_t z = corner[2]; z < corner[2] + edge; ++z)
        for (uint32_t y = corner[1]; y < corner[1] + edge; ++y)
          for (uint32_t x = corner[0]; x < corner[0] + edge; ++x) {
            const uint32_t bit = voxel_in_brick(static_cast<uint16_t>(x), static_cast<uint16_t>(y), static_cast<uint16_t>(z)) * 2;
            words[bit >> 6] |= value << (bit & 63);
          }
      return;
    }
    if (depth == kBrickDepth) {
      brick = static_cast<uint32_t>(mixed.size() / kWordsPerBrick);
      mixed.resize(mixed.size() + kWordsPerBrick, 0);
      entry(corner[0] >> kBrickShift, corner[1] >> kBrickShift, corner[2] >> kBrickShift) =
          kFirstMixed + (part << kPartShift) + brick;
    }
    const uint8_t mask = storage.child_mask(ref);
    for (int child = 0; child < 8; ++child)
      if ((mask >> child) & 1)
        fill(storage.child(ref, child), depth + 1, child_corner(corner, depth, child), mixed, part, brick);
  }

  /// fill() of the whole tree, the root's 8 subtrees in parallel (their boxes, and so
  /// their bricks, are disjoint), each into a brick list of its own; then one list.
  void fill_tree() {
    const NodeRef root{kRootArena, 0};
    std::array<std::vector<uint64_t>, 8> parts;
    if (!storage.has_children(root)) {
      fill(root, 0, {0, 0, 0}, parts[0], 0, 0);
    } else {
      const uint8_t mask = storage.child_mask(root);
      tbb::parallel_for(0, 8, [&](int child) {
        if ((mask >> child) & 1) fill(storage.child(root, child), 1, child_corner({0, 0, 0}, 0, child), parts[child], child, 0);
      });
    }
    std::array<uint32_t, 8> first_brick{};
    std::size_t words = 0;
    for (int part = 0; part < 8; ++part) {
      first_brick[part] = static_cast<uint32_t>(words / kWordsPerBrick);
      words += parts[part].size();
    }
    grid.mixed_.reserve(words);
    for (const auto& part : parts) grid.mixed_.insert(grid.mixed_.end(), part.begin(), part.end());
    for (uint32_t& value : grid.table_) {
      if (value < kFirstMixed) continue;
      const uint32_t tagged = value - kFirstMixed;
      value = kFirstMixed + first_brick[tagged >> kPartShift] + (tagged & ((1u << kPartShift) - 1));
    }
  }
};

std::optional<ClassGrid> ClassGrid::build(const OctreeStorage& storage, float occupied_log_odds, std::size_t max_bricks) {
  ClassGrid grid;
  if (!storage.has_root) return grid;  // no bricks: every voxel unknown
  Builder builder{storage, occupied_log_odds, grid};
  const NodeRef root{kRootArena, 0};
  builder.cover(root, 0, {0, 0, 0});
  std::size_t bricks = 1;
  for (int axis = 0; axis < 3; ++axis) {
    grid.min_[axis] = builder.low[axis];
    grid.size_[axis] = builder.high[axis] - builder.low[axis] + 1;
    bricks *= grid.size_[axis];
  }
  // Fewer than 2^kPartShift bricks, so that fill_tree's tagged entries fit.
  if (bricks > std::min<std::size_t>(max_bricks, (std::size_t{1} << kPartShift) - 1)) return std::nullopt;
  grid.table_.assign(bricks, static_cast<uint32_t>(VoxelClass::unknown));
  builder.fill_tree();
  return grid;
}

}  // namespace octoray::detail
