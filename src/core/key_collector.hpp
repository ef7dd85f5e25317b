// SPDX-License-Identifier: BSD-3-Clause
// Stage 2: per-scan dedup without a node-based hash set. Keys are grouped into bricks of
// 8x8x8 voxels (the low 9 bits of the Morton code); each brick holds a free and an
// occupied bitset, found through an open-addressing table. Reading the bricks in Morton
// order yields the scan's updates already sorted and unique, occupied winning.
#pragma once

#include "core/huge_pages.hpp"
#include "core/octree_update.hpp"
#include "core/walk_key.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <new>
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

  /// The brick of packed brick coordinates (`packed_brick`: key >> 3 in 16-bit fields x, y,
  /// z, as the AVX2 lanes hold keys), created empty when new. Bricks never move (they live
  /// in fixed chunks): the reference holds until clear().
  /// The look-up's common case, a hit in the first slot, is inline: a Cursor's walk calls
  /// this at every brick it enters, and a call would cost it its registers.
  Brick& brick_at(uint64_t packed) {
    const Slot& slot = slots_[slot_of(packed, slot_mask_)];
    return slot.packed_plus_one == packed + 1 ? *slot.brick : find_or_insert(packed);
  }

  /// Adds keys through a brick pointer of its own: a local Cursor stays in registers, where
  /// the collector's members would be reloaded after every bit store. Several cursors (and
  /// walk cursors) may add to one collector.
  class Cursor {
   public:
    explicit Cursor(KeyCollector& collector) : collector_(collector) {}
    void add_free(const Key& key) { set_bit(brick_for(key).free_bits, key); }
    void add_occupied(const Key& key) { set_bit(brick_for(key).occupied_bits, key); }

   private:
    Brick& brick_for(const Key& key) {
      const uint64_t packed = packed_brick(key);
      if (packed != packed_) {
        brick_ = &collector_.brick_at(packed);
        packed_ = packed;
      }
      return *brick_;
    }
    KeyCollector& collector_;
    uint64_t packed_ = ~uint64_t{0};
    Brick* brick_ = nullptr;
  };

  /// Two cursors add a ray walk's free keys (WalkKey, ray_keys.hpp), each finding a step's
  /// brick in its own way; trace_points picks one for each ray by its length. Both are
  /// locals of the walk, so that their state stays in registers: a member of a longer-lived
  /// object would be reloaded after every bit store (a uint64_t store may alias it).
  ///
  /// BrickChangeCursor looks the brick up only when the walk enters another one (a step
  /// costs a compare): the cheaper way for a ray that crosses few brick borders.
  class BrickChangeCursor {
   public:
    explicit BrickChangeCursor(KeyCollector& collector) : collector_(collector) {}
    void add_free(const WalkKey& key) {
      if ((key.fields ^ entry_) & kAboveBrick) {
        brick_ = &collector_.brick_at(packed_brick(key));
        entry_ = key.fields;
      }
      const unsigned local = local_index(key);
      brick_->free_bits[kLocalBits.word[local]] |= kLocalBits.bit[local];
    }

   private:
    /// The bits of a WalkKey's fields above the low 3: its brick.
    static constexpr uint64_t kAboveBrick = ~((uint64_t{7}) | (uint64_t{7} << WalkKey::kFieldBits) |
                                              (uint64_t{7} << (2 * WalkKey::kFieldBits)));
    KeyCollector& collector_;
    /// The walk key that entered the brick; all ones differ from every WalkKey (whose bit 63 is 0).
    uint64_t entry_ = ~uint64_t{0};
    Brick* brick_ = nullptr;
  };

  /// EveryStepCursor looks the brick up at every step, mostly a hit in the first slot (a
  /// branch that predicts well). On a long ray the walk enters another brick about every
  /// eighth step, at random, and BrickChangeCursor's branch on it mispredicts so often that
  /// this costs less.
  class EveryStepCursor {
   public:
    explicit EveryStepCursor(KeyCollector& collector) : collector_(collector) {}
    void add_free(const WalkKey& key) {
      const unsigned local = local_index(key);
      collector_.brick_at(packed_brick(key)).free_bits[kLocalBits.word[local]] |= kLocalBits.bit[local];
    }

   private:
    KeyCollector& collector_;
  };

  /// Forgets all keys, keeping the memory for the next scan.
  void clear();
  bool empty() const { return brick_count_ == 0; }
  std::size_t brick_count() const { return brick_count_; }
  std::size_t memory_bytes() const;

  /// Brick codes (Morton code >> 9) in insertion order, and the brick of each.
  /// Computed here: the table is keyed by packed brick coordinates, cheaper per step.
  std::vector<uint64_t> brick_codes() const;
  const Brick& brick(std::size_t i) const { return brick_chunks_[i / kChunkBricks][i % kChunkBricks]; }

  /// Appends the sorted unique updates of all keys added since clear(); `out` grows once,
  /// by the exact count.
  void extract_sorted(UpdateList& out) const;

 private:
  /// A brick's first probe: bits from 32 up of a Fibonacci product, which depend on every
  /// field (bits 20-31, the first choice, did not on z: bricks stacked in z all shared a
  /// first slot and went on to find_or_insert's probes).
  static std::size_t slot_of(uint64_t packed, std::size_t slot_mask) {
    return static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ull) >> 32) & slot_mask;
  }
  static uint64_t packed_brick(const Key& key) {
    return (uint64_t{key.x} >> 3) | ((uint64_t{key.y} >> 3) << 16) | ((uint64_t{key.z} >> 3) << 32);
  }
  /// packed_brick(key.key()) without unpacking the key: bits 3-15 of each field.
  static uint64_t packed_brick(const WalkKey& key) {
    static_assert(WalkKey::kFieldBits == 21);
    const uint64_t f = key.fields;
    return ((f >> 3) & 0x1FFF) | ((f >> 8) & (uint64_t{0x1FFF} << 16)) | ((f >> 13) & (uint64_t{0x1FFF} << 32));
  }
  /// (x & 7) | (y & 7) << 3 | (z & 7) << 6 of a WalkKey by one multiply: the low 3 bits
  /// of its fields (bits 0, 21, 42) shifted by 48, 30 and 12 land in bits 48-50, 51-53 and
  /// 54-56; the other six shifted copies fall below bit 48 or beyond bit 63, all in bits of
  /// their own, so the sum carries nothing into bits 48-56.
  static unsigned local_index(const WalkKey& key) {
    static_assert(WalkKey::kFieldBits == 21);
    constexpr uint64_t kLowBits = 7 | (uint64_t{7} << 21) | (uint64_t{7} << 42);
    constexpr uint64_t kGather = (uint64_t{1} << 48) | (uint64_t{1} << 30) | (uint64_t{1} << 12);
    return static_cast<unsigned>(((key.fields & kLowBits) * kGather) >> 48);
  }
  static void set_bit(uint64_t* bits, const Key& key) {
    const unsigned local = (key.x & 7) | ((key.y & 7) << 3) | ((key.z & 7) << 6);
    bits[kLocalBits.word[local]] |= kLocalBits.bit[local];
  }
  void add(const Key& key, bool occupied) {
    const uint64_t packed = packed_brick(key);
    if (packed != last_packed_) {
      last_brick_ = &brick_at(packed);
      last_packed_ = packed;
    }
    set_bit(occupied ? last_brick_->occupied_bits : last_brick_->free_bits, key);
  }
  Brick& brick_ref(std::size_t i) { return brick_chunks_[i / kChunkBricks][i % kChunkBricks]; }
  Brick& find_or_insert(uint64_t packed);
  void add_chunk();
  void grow();

  /// Where the voxel (x | y << 3 | z << 6) & 511 of a brick has its bit: the word and the
  /// bit of its Morton index in the brick, both looked up, as a walk's step would otherwise
  /// spend four shifts and moves on them.
  struct LocalBits {
    std::array<uint64_t, 512> bit;  ///< 1 << (morton & 63)
    std::array<uint8_t, 512> word;  ///< morton >> 6
  };
  static const LocalBits kLocalBits;

  /// A slot's brick beside its coordinates: one cache line per look-up.
  struct Slot {
    uint64_t packed_plus_one;  ///< packed brick coordinates + 1 (0 = empty)
    Brick* brick;
  };
  static_assert(sizeof(Slot) == 16 && sizeof(Brick*) == 8);
  std::vector<Slot> slots_;
  std::size_t slot_mask_;  ///< slots_.size() - 1
  std::vector<uint64_t> brick_packed_;
  static constexpr std::size_t kChunkBricks = kHugePageBytes / sizeof(Brick);  ///< 16384 bricks
  /// A chunk's memory is written only brick by brick, as bricks are used, so a small scan
  /// touches only the pages of its bricks; the first chunk stays in small pages for the
  /// same reason, later ones are one huge page each.
  struct ChunkFree {
    void operator()(Brick* chunk) const { ::operator delete(chunk, std::align_val_t(kHugePageBytes)); }
  };
  /// Kept by clear(), for the next scan.
  std::vector<std::unique_ptr<Brick[], ChunkFree>> brick_chunks_;
  std::size_t brick_count_ = 0;
  uint64_t last_packed_ = ~uint64_t{0};
  Brick* last_brick_ = nullptr;
};

/// How many updates a brick emits: its voxels in either set.
std::size_t brick_update_count(const KeyCollector::Brick& brick);

/// Writes the updates of one brick at `out`, in Morton order, occupied winning over free;
/// returns the end of what it wrote (brick_update_count entries).
VoxelUpdate* emit_brick_updates(uint64_t brick_code, const KeyCollector::Brick& brick, VoxelUpdate* out);

}  // namespace octoray::detail
