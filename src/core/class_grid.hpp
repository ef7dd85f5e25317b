// SPDX-License-Identifier: BSD-3-Clause
// A read-only copy of what castRay asks of each voxel (occupied, free or unknown), laid
// out so that a lookup is two array reads instead of a walk down the tree: worth building
// once for a large batch of rays, whose cost is otherwise one tree lookup per voxel.
#pragma once

#include "core/octree_storage.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace octoray::detail {

/// castRay's question about a voxel: the deepest node that covers it is occupied
/// (log-odds >= threshold), free, or there is none.
enum class VoxelClass : uint8_t { unknown = 0, free = 1, occupied = 2 };

/// A dense grid of bricks of 8^3 voxels (the boxes of the depth-13 nodes) over the key
/// box of the tree's nodes. A brick that one node of depth <= 13 covers (or none does)
/// holds that one class; a brick with finer nodes holds 2 bits a voxel. Everything
/// outside the grid is unknown, as it is outside every node.
class ClassGrid {
 public:
  /// The grid of `storage` with voxels at or above `occupied_log_odds` occupied; nothing
  /// when it would take more than `max_bricks` bricks (a tree whose nodes span a box
  /// much larger than they fill).
  static std::optional<ClassGrid> build(const OctreeStorage& storage, float occupied_log_odds, std::size_t max_bricks);

  /// The brick of one voxel: its one class, or its voxels' classes.
  struct Brick {
    VoxelClass uniform = VoxelClass::unknown;
    const uint64_t* voxels = nullptr;  ///< 2 bits a voxel; null for a uniform brick

    VoxelClass at(uint16_t x, uint16_t y, uint16_t z) const {
      if (!voxels) return uniform;
      const uint32_t bit = voxel_in_brick(x, y, z) * 2;
      return static_cast<VoxelClass>((voxels[bit >> 6] >> (bit & 63)) & 3);
    }
  };

  Brick brick(uint16_t x, uint16_t y, uint16_t z) const {
    // Unsigned: a brick below the grid's corner wraps to a large index and is outside.
    const uint32_t bx = static_cast<uint32_t>(x >> kBrickShift) - min_[0];
    const uint32_t by = static_cast<uint32_t>(y >> kBrickShift) - min_[1];
    const uint32_t bz = static_cast<uint32_t>(z >> kBrickShift) - min_[2];
    if (bx >= size_[0] || by >= size_[1] || bz >= size_[2]) return Brick{};
    const uint32_t entry = table_[(static_cast<std::size_t>(bz) * size_[1] + by) * size_[0] + bx];
    if (entry < kFirstMixed) return Brick{static_cast<VoxelClass>(entry), nullptr};
    return Brick{VoxelClass::unknown, mixed_.data() + static_cast<std::size_t>(entry - kFirstMixed) * kWordsPerBrick};
  }

  VoxelClass at(uint16_t x, uint16_t y, uint16_t z) const { return brick(x, y, z).at(x, y, z); }

  static constexpr int kBrickShift = 3;  ///< 8 voxels a brick edge

  /// The layout, for walks that read it directly (cast_lanes.cpp): `table` holds
  /// size[0] * size[1] * size[2] entries, x fastest, from the brick at `min`; an entry below
  /// kFirstMixed is a VoxelClass, else mixed brick (entry - kFirstMixed), kWordsPerBrick
  /// words of `mixed` with voxel_in_brick(x, y, z) at 2 bits each.
  struct Layout {
    const uint32_t* table;
    const uint64_t* mixed;
    const uint32_t* min;
    const uint32_t* size;
  };
  Layout layout() const { return Layout{table_.data(), mixed_.data(), min_, size_}; }
  std::size_t mixed_word_count() const { return mixed_.size(); }  ///< of layout().mixed
  static constexpr uint32_t kFirstMixed = 3;  ///< table entries below are a VoxelClass
  static constexpr uint32_t kWordsPerBrick = 512 * 2 / 64;
  static uint32_t voxel_in_brick(uint16_t x, uint16_t y, uint16_t z) {
    return static_cast<uint32_t>((x & 7) | ((y & 7) << 3) | ((z & 7) << 6));
  }

  std::size_t memory_bytes() const { return table_.size() * sizeof(uint32_t) + mixed_.size() * sizeof(uint64_t); }

 private:
  static constexpr int kBrickDepth = kTreeDepth - kBrickShift;
  static constexpr int kPartShift = 28;  ///< while building: a table entry's root subtree

  struct Builder;

  uint32_t min_[3] = {0, 0, 0};   ///< brick coordinates (key >> 3) of the grid's corner
  uint32_t size_[3] = {0, 0, 0};  ///< bricks along each axis
  std::vector<uint32_t> table_;   ///< x fastest: a VoxelClass, or kFirstMixed + mixed brick
  std::vector<uint64_t> mixed_;   ///< kWordsPerBrick words a mixed brick
};

}  // namespace octoray::detail
