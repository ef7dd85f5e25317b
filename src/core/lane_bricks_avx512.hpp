// SPDX-License-Identifier: BSD-3-Clause
// LaneBricks (lane_bricks.hpp) for the eight AVX-512 lanes: the same bricks, slots and
// bits, with lanes chosen by mask registers, so a blend is one masked move and the brick look-up
// gathers only the lanes that entered a new brick.
#pragma once

#include "core/key_collector.hpp"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace octoray::detail {

/// brick_morton (lane_bricks.hpp) of eight keys.
[[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] inline __m512i brick_morton(__m512i key) {
  const __m512i spread_table =
      _mm512_broadcast_i32x4(_mm_setr_epi8(0, 1, 8, 9, 64, 65, 72, 73, 0, 0, 0, 0, 0, 0, 0, 0));
  const __m512i spread =
      _mm512_shuffle_epi8(spread_table, _mm512_and_si512(key, _mm512_set1_epi64(0x0000000700070007)));
  return _mm512_ternarylogic_epi64(spread, _mm512_srli_epi64(spread, 15), _mm512_srli_epi64(spread, 30), 0xFE);
}

class LaneBricksAvx512 {
  static_assert(offsetof(KeyCollector::Brick, free_bits) == 0);

 public:
  static constexpr int kLanes = 8;

  /// Lanes that do not emit OR their bit into `sink`, a word outside this object so that
  /// the object stays in registers.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw")]] LaneBricksAvx512(KeyCollector& collector, uint64_t& sink)
      : collector_(collector),
        brick_key_(_mm512_set1_epi64(-1)),
        free_bits_(_mm512_setzero_si512()),
        sink_address_(_mm512_set1_epi64(static_cast<long long>(reinterpret_cast<uintptr_t>(&sink)))) {}

  /// Sets the free bit of each key (16-bit fields x, y, z of a 64-bit lane) of the lanes
  /// set in `emit_lanes`.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] void add_free(__m512i key,
                                                                                   __mmask8 emit_lanes) {
    const __m512i brick = _mm512_srli_epi16(key, 3);
    enter_bricks(brick, _mm512_mask_cmpneq_epi64_mask(emit_lanes, brick, brick_key_));

    // The bit by a rotate, which takes the Morton index modulo 64 itself.
    const __m512i morton = brick_morton(key);
    const __m512i word_offset = _mm512_and_si512(_mm512_srli_epi64(morton, 3), _mm512_set1_epi64(0x38));
    const __m512i bit = _mm512_rolv_epi64(_mm512_set1_epi64(1), morton);
    const __m512i address = _mm512_mask_add_epi64(sink_address_, emit_lanes, free_bits_, word_offset);
    alignas(64) uint64_t addresses[kLanes];
    alignas(64) uint64_t bits[kLanes];
    _mm512_store_si512(reinterpret_cast<__m512i*>(addresses), address);
    _mm512_store_si512(reinterpret_cast<__m512i*>(bits), bit);
    for (int lane = 0; lane < kLanes; ++lane) *reinterpret_cast<uint64_t*>(addresses[lane]) |= bits[lane];
  }

 private:
  /// Looks up the bricks of the lanes in `moved`: their first probes by masked gathers,
  /// the scalar path only for lanes whose brick is not in its first slot.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] void enter_bricks(__m512i brick,
                                                                                       __mmask8 moved) {
    const auto* slots = static_cast<const long long*>(collector_.slot_table());
    const __m512i factor = _mm512_set1_epi64(static_cast<long long>(KeyCollector::kSlotHashFactor));
    const __m512i slot_mask = _mm512_set1_epi64(static_cast<long long>(collector_.slot_mask()));
    const __m512i offset =
        _mm512_slli_epi64(_mm512_and_si512(_mm512_srli_epi64(_mm512_mullo_epi64(brick, factor), 20), slot_mask), 4);
    // Gathered into zeros, not merged into free_bits_: a merge would chain each step's
    // words to the last step's gather through its latency.
    const __m512i in_slot = _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), moved, offset, slots, 1);
    const __m512i slot_brick = _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), moved, offset, slots + 1, 1);
    const __mmask8 hit = _mm512_mask_cmpeq_epi64_mask(moved, in_slot, _mm512_add_epi64(brick, _mm512_set1_epi64(1)));
    free_bits_ = _mm512_mask_mov_epi64(free_bits_, hit, slot_brick);
    brick_key_ = _mm512_mask_mov_epi64(brick_key_, moved, brick);
    const __mmask8 missed = _kandn_mask8(hit, moved);
    if (missed != 0) look_up_missed(brick, missed);
  }

  /// KeyCollector::brick_at (which inserts new bricks) for the lanes in `missed`.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw")]] void look_up_missed(__m512i brick, __mmask8 missed) {
    alignas(64) uint64_t keys[kLanes];
    _mm512_store_si512(reinterpret_cast<__m512i*>(keys), brick);
    long long found[kLanes] = {};
    for (int lane = 0; lane < kLanes; ++lane)
      if ((missed >> lane) & 1)
        found[lane] = static_cast<long long>(reinterpret_cast<uintptr_t>(collector_.brick_at(keys[lane]).free_bits));
    // From registers, not reloaded from the scalar stores (see LaneBricks::look_up_missed).
    free_bits_ = _mm512_mask_mov_epi64(
        free_bits_, missed,
        _mm512_setr_epi64(found[0], found[1], found[2], found[3], found[4], found[5], found[6], found[7]));
  }

  KeyCollector& collector_;
  /// Each lane's brick (key >> 3 per field; no key's brick at first) and its free words.
  __m512i brick_key_;
  __m512i free_bits_;
  __m512i sink_address_;
};

}  // namespace octoray::detail
