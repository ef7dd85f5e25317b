// SPDX-License-Identifier: BSD-3-Clause
// Stage 2: per-scan dedup without a node-based hash set. Keys are grouped into bricks of
// 8x8x8 voxels (the low 9 bits of the Morton code); each brick holds a free and an
// occupied bitset, found through an open-addressing table. Reading the bricks in Morton
// order yields the scan's updates already sorted and unique, occupied winning.
#pragma once

#include <octoray/octree.hpp>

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

  void add_free(const Key& key) { add(morton_code(key), false); }
  void add_occupied(const Key& key) { add(morton_code(key), true); }

  /// Forgets all keys, keeping the memory for the next scan.
  void clear();
  bool empty() const { return brick_codes_.empty(); }
  std::size_t brick_count() const { return brick_codes_.size(); }
  std::size_t memory_bytes() const;

  /// Brick codes (Morton code >> 9) in insertion order, and the brick of each.
  std::span<const uint64_t> brick_codes() const { return brick_codes_; }
  const Brick& brick(std::size_t i) const { return bricks_[i]; }

  /// Appends the sorted unique updates of all keys added since clear().
  void extract_sorted(std::vector<VoxelUpdate>& out) const;

 private:
  void add(uint64_t morton, bool occupied) {
    const uint64_t brick_code = morton >> 9;
    if (brick_code != last_code_) {
      last_index_ = find_or_insert(brick_code);
      last_code_ = brick_code;
    }
    const unsigned local = static_cast<unsigned>(morton & 511);
    uint64_t* bits = occupied ? bricks_[last_index_].occupied_bits : bricks_[last_index_].free_bits;
    bits[local >> 6] |= uint64_t{1} << (local & 63);
  }
  uint32_t find_or_insert(uint64_t brick_code);
  void grow();

  std::vector<uint64_t> slots_;  ///< brick code + 1 (0 = empty)
  std::vector<uint32_t> slot_brick_;
  std::vector<uint64_t> brick_codes_;
  std::vector<Brick> bricks_;
  uint64_t last_code_ = ~uint64_t{0};
  uint32_t last_index_ = 0;
};

/// Emits the updates of one brick, in Morton order, occupied winning over free.
void emit_brick_updates(uint64_t brick_code, const KeyCollector::Brick& brick, std::vector<VoxelUpdate>& out);

}  // namespace octoray::detail
