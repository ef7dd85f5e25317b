// SPDX-License-Identifier: BSD-3-Clause
// Stage 2: per-scan dedup without a node-based hash set. Keys are grouped into bricks of
// 8x8x8 voxels (the low 9 bits of the Morton code); each brick holds a free and an
// occupied bitset, found through an open-addressing table. Reading the bricks in Morton
// order yields the scan's updates already sorted and unique, occupied winning.
#pragma once

#include "core/octree_update.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace octoray::detail {

class KeyCollector {
 public:
  struct Brick {
    uint64_t free_bits[8] = {};
    uint64_t occupied_bits[8] = {};
  };

  KeyCollector();

  void add_free(const Key& key) { add(key, false); }
  void add_occupied(const Key& key) { add(key, true); }

  /// Forgets all keys, keeping the memory for the next scan.
  void clear();
  bool empty() const { return bricks_.empty(); }
  std::size_t brick_count() const { return bricks_.size(); }
  std::size_t memory_bytes() const;

  /// Brick codes (Morton code >> 9) in insertion order, and the brick of each.
  /// Computed here: the table is keyed by packed brick coordinates, cheaper per step.
  std::vector<uint64_t> brick_codes() const;
  const Brick& brick(std::size_t i) const { return bricks_[i]; }

  /// Appends the sorted unique updates of all keys added since clear().
  void extract_sorted(std::vector<VoxelUpdate>& out) const;

 private:
  void add(const Key& key, bool occupied) {
    const uint64_t packed = (uint64_t{key.x} >> 3) | ((uint64_t{key.y} >> 3) << 13) | ((uint64_t{key.z} >> 3) << 26);
    if (packed != last_packed_) {
      last_index_ = find_or_insert(packed);
      last_packed_ = packed;
    }
    const unsigned local = kLocalMorton[(key.x & 7) | ((key.y & 7) << 3) | ((key.z & 7) << 6)];
    uint64_t* bits = occupied ? bricks_[last_index_].occupied_bits : bricks_[last_index_].free_bits;
    bits[local >> 6] |= uint64_t{1} << (local & 63);
  }
  uint32_t find_or_insert(uint64_t packed);
  void grow();

  /// Morton index inside a brick of the voxel (x | y << 3 | z << 6) & 511.
  static const std::array<uint16_t, 512> kLocalMorton;

  std::vector<uint64_t> slots_;  ///< packed brick coordinates + 1 (0 = empty)
  std::vector<uint32_t> slot_brick_;
  std::vector<uint64_t> brick_packed_;
  std::vector<Brick> bricks_;
  uint64_t last_packed_ = ~uint64_t{0};
  uint32_t last_index_ = 0;
};

/// Emits the updates of one brick, in Morton order, occupied winning over free.
void emit_brick_updates(uint64_t brick_code, const KeyCollector::Brick& brick, std::vector<VoxelUpdate>& out);

}  // namespace octoray::detail
