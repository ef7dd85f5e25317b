// SPDX-License-Identifier: BSD-3-Clause
// Stage 2 for four lanes at once: each lane's free key becomes a bit of its brick in the
// lanes' registers (brick coordinates, the Morton bit inside the brick, the word's address),
// so a step costs one scalar OR per lane instead of unpacking, repacking and a table look-up
// for each key. The bricks and their bits are KeyCollector's: the same sets as its Cursor.
#pragma once

#include "core/key_collector.hpp"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace octoray::detail {

/// Where a key's bit lies in its brick's bitset: the word's byte offset and the bit.
struct BrickBits {
  __m256i word_offset;
  __m256i bit;
};

/// KeyCollector's Morton index inside the brick of four keys (16-bit fields x, y, z of a
/// 64-bit lane) in bits 0-8 of each lane, bits 9-15 clear and higher ones not: each
/// field's low 3 bits spread to every third bit (a byte shuffle), then x, y, z interleaved
/// as morton_code does. Bits from 16 up are the other fields' spreads, which neither the
/// word offset nor the bit below reads.
[[gnu::target("avx2")]] inline __m256i brick_morton(__m256i key) {
  const __m256i spread_table = _mm256_setr_epi8(0, 1, 8, 9, 64, 65, 72, 73, 0, 0, 0, 0, 0, 0, 0, 0,  //
                                                0, 1, 8, 9, 64, 65, 72, 73, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m256i spread =
      _mm256_shuffle_epi8(spread_table, _mm256_and_si256(key, _mm256_set1_epi64x(0x0000000700070007)));
  return _mm256_or_si256(spread, _mm256_or_si256(_mm256_srli_epi64(spread, 15), _mm256_srli_epi64(spread, 30)));
}

/// BrickBits of four keys (16-bit fields x, y, z of a 64-bit lane).
[[gnu::target("avx2")]] inline BrickBits brick_bits(__m256i key) {
  const __m256i morton = brick_morton(key);
  return {_mm256_and_si256(_mm256_srli_epi64(morton, 3), _mm256_set1_epi64x(0x38)),
          _mm256_sllv_epi64(_mm256_set1_epi64x(1), _mm256_and_si256(morton, _mm256_set1_epi64x(63)))};
}

class LaneBricks {
  // A slot's Brick* is taken as the address of the brick's free words.
  static_assert(offsetof(KeyCollector::Brick, free_bits) == 0);

 public:
  static constexpr int kLanes = 4;

  /// Lanes that do not emit OR their bit into `sink`: a word outside this object, which can
  /// then stay in registers (an object whose address is taken lives in memory).
  [[gnu::target("avx2")]] LaneBricks(KeyCollector& collector, uint64_t& sink)
      : collector_(collector),
        brick_key_(_mm256_set1_epi64x(-1)),
        free_bits_(_mm256_setzero_si256()),
        sink_address_(_mm256_set1_epi64x(static_cast<long long>(reinterpret_cast<uintptr_t>(&sink)))) {}

  /// Sets the free bit of each key (16-bit fields x, y, z of a 64-bit lane) of the lanes
  /// that are all ones in `emit_lanes`.
  [[gnu::target("avx2")]] void add_free(__m256i key, __m256i emit_lanes) {
    const __m256i brick = _mm256_srli_epi16(key, 3);
    const __m256i moved = _mm256_andnot_si256(_mm256_cmpeq_epi64(brick, brick_key_), emit_lanes);
    enter_bricks(brick, moved);

    const BrickBits bits_of_key = brick_bits(key);
    const __m256i address =
        _mm256_blendv_epi8(sink_address_, _mm256_add_epi64(free_bits_, bits_of_key.word_offset), emit_lanes);
    const __m256i bit = bits_of_key.bit;

    alignas(32) uint64_t addresses[kLanes];
    alignas(32) uint64_t bits[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(addresses), address);
    _mm256_store_si256(reinterpret_cast<__m256i*>(bits), bit);
    for (int lane = 0; lane < kLanes; ++lane) *reinterpret_cast<uint64_t*>(addresses[lane]) |= bits[lane];
  }

 private:
  /// Looks up the bricks of the lanes all ones in `moved`, a ray having stepped into a new
  /// brick (about every eighth step of a lane, at random): the first probe of all four lanes
  /// by gathers, every step, since a branch on `moved` mispredicts so often that it cost more
  /// than the look-ups. Only lanes whose brick is not in its first slot take the scalar path.
  [[gnu::target("avx2")]] void enter_bricks(__m256i brick, __m256i moved) {
    const auto* slots = static_cast<const long long*>(collector_.slot_table());
    const __m256i offset = _mm256_slli_epi64(
        _mm256_and_si256(_mm256_srli_epi64(multiply(brick, KeyCollector::kSlotHashFactor), KeyCollector::kSlotHashShift),
                         _mm256_set1_epi64x(static_cast<long long>(collector_.slot_mask()))),
        4);
    const __m256i in_slot = _mm256_i64gather_epi64(slots, offset, 1);
    const __m256i slot_brick = _mm256_i64gather_epi64(slots + 1, offset, 1);
    const __m256i hit = _mm256_cmpeq_epi64(in_slot, _mm256_add_epi64(brick, _mm256_set1_epi64x(1)));
    free_bits_ = _mm256_blendv_epi8(free_bits_, slot_brick, _mm256_and_si256(moved, hit));
    brick_key_ = _mm256_blendv_epi8(brick_key_, brick, moved);
    const __m256i missed = _mm256_andnot_si256(hit, moved);
    if (!_mm256_testz_si256(missed, missed)) look_up_missed(brick, missed);
  }

  /// `brick * factor` modulo 2^64 in each lane (GCC builds it from 32-bit products: AVX2
  /// has no 64-bit one).
  [[gnu::target("avx2")]] static __m256i multiply(__m256i value, uint64_t factor) {
    using Lanes64 = uint64_t __attribute__((vector_size(32)));
    return reinterpret_cast<__m256i>(reinterpret_cast<Lanes64>(value) * factor);
  }

  /// The scalar look-up (KeyCollector::brick_at, which inserts new bricks) for the lanes in
  /// `missed`.
  [[gnu::target("avx2")]] void look_up_missed(__m256i brick, __m256i missed) {
    const int missed_lanes = _mm256_movemask_pd(_mm256_castsi256_pd(missed));
    alignas(32) uint64_t keys[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(keys), brick);
    long long found[kLanes] = {};
    for (int lane = 0; lane < kLanes; ++lane)
      if ((missed_lanes >> lane) & 1)
        found[lane] = static_cast<long long>(reinterpret_cast<uintptr_t>(collector_.brick_at(keys[lane]).free_bits));
    // Built from registers, not read back from four scalar stores: a wide load of narrower
    // stores cannot be forwarded and stalls the loop (perf annotate put 10 % of it there).
    free_bits_ = _mm256_blendv_epi8(free_bits_, _mm256_setr_epi64x(found[0], found[1], found[2], found[3]), missed);
  }

  KeyCollector& collector_;
  /// Each lane's brick (key >> 3 per field; no key's brick at first) and its free words.
  __m256i brick_key_;
  __m256i free_bits_;
  __m256i sink_address_;
};

}  // namespace octoray::detail
