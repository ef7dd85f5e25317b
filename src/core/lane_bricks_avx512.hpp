// SPDX-License-Identifier: BSD-3-Clause
// LaneBricks (lane_bricks.hpp) for the AVX-512VL lanes: the same bricks, slots and bits,
// with lanes chosen by mask registers, so a blend is one masked move and the brick look-up
// gathers only the lanes that entered a new brick.
#pragma once

#include "core/key_collector.hpp"
#include "core/lane_bricks.hpp"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace octoray::detail {

class LaneBricksAvx512 {
  static_assert(offsetof(KeyCollector::Brick, free_bits) == 0);

 public:
  static constexpr int kLanes = 4;

  /// Lanes that do not emit OR their bit into `sink`, a word outside this object so that
  /// the object stays in registers.
  [[gnu::target("avx2,avx512f,avx512vl,avx512dq,avx512bw")]] LaneBricksAvx512(KeyCollector& collector,
                                                                               uint64_t& sink)
      : collector_(collector),
        brick_key_(_mm256_set1_epi64x(-1)),
        free_bits_(_mm256_setzero_si256()),
        sink_address_(_mm256_set1_epi64x(static_cast<long long>(reinterpret_cast<uintptr_t>(&sink)))) {}

  /// Sets the free bit of each key (16-bit fields x, y, z of a 64-bit lane) of the lanes
  /// set in `emit_lanes`.
  [[gnu::target("avx2,avx512f,avx512vl,avx512dq,avx512bw"), gnu::always_inline]] void add_free(__m256i key,
                                                                                               __mmask8 emit_lanes) {
    const __m256i brick = _mm256_srli_epi16(key, 3);
    enter_bricks(brick, _mm256_mask_cmpneq_epi64_mask(emit_lanes, brick, brick_key_));

    // The bit by a rotate, which takes the Morton index modulo 64 itself.
    const __m256i morton = brick_morton(key);
    const __m256i word_offset = _mm256_and_si256(_mm256_srli_epi64(morton, 3), _mm256_set1_epi64x(0x38));
    const __m256i bit = _mm256_rolv_epi64(_mm256_set1_epi64x(1), morton);
    const __m256i address = _mm256_mask_add_epi64(sink_address_, emit_lanes, free_bits_, word_offset);
    alignas(32) uint64_t addresses[kLanes];
    alignas(32) uint64_t bits[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(addresses), address);
    _mm256_store_si256(reinterpret_cast<__m256i*>(bits), bit);
    for (int lane = 0; lane < kLanes; ++lane) *reinterpret_cast<uint64_t*>(addresses[lane]) |= bits[lane];
  }

 private:
  /// Looks up the bricks of the lanes in `moved`: their first probes by masked gathers,
  /// the scalar path only for lanes whose brick is not in its first slot.
  [[gnu::target("avx2,avx512f,avx512vl,avx512dq,avx512bw"), gnu::always_inline]] void enter_bricks(__m256i brick,
                                                                                                   __mmask8 moved) {
    const auto* slots = static_cast<const long long*>(collector_.slot_table());
    const __m256i hash = _mm256_mullo_epi64(brick, _mm256_set1_epi64x(static_cast<long long>(KeyCollector::kSlotHashFactor)));
    const __m256i offset = _mm256_slli_epi64(
        _mm256_and_si256(_mm256_srli_epi64(hash, 20), _mm256_set1_epi64x(static_cast<long long>(collector_.slot_mask()))),
        4);
    // Gathered into zeros, not merged into free_bits_: a merge would chain each step's
    // words to the last step's gather through its latency.
    const __m256i in_slot = _mm256_mmask_i64gather_epi64(_mm256_setzero_si256(), moved, offset, slots, 1);
    const __m256i slot_brick = _mm256_mmask_i64gather_epi64(_mm256_setzero_si256(), moved, offset, slots + 1, 1);
    const __mmask8 hit = _mm256_mask_cmpeq_epi64_mask(moved, in_slot, _mm256_add_epi64(brick, _mm256_set1_epi64x(1)));
    free_bits_ = _mm256_mask_mov_epi64(free_bits_, hit, slot_brick);
    brick_key_ = _mm256_mask_mov_epi64(brick_key_, moved, brick);
    const __mmask8 missed = _kandn_mask8(hit, moved);
    if (missed != 0) look_up_missed(brick, missed);
  }

  /// KeyCollector::brick_at (which inserts new bricks) for the lanes in `missed`.
  [[gnu::target("avx2,avx512f,avx512vl,avx512dq,avx512bw")]] void look_up_missed(__m256i brick, __mmask8 missed) {
    alignas(32) uint64_t keys[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(keys), brick);
    long long found[kLanes] = {};
    for (int lane = 0; lane < kLanes; ++lane)
      if ((missed >> lane) & 1)
        found[lane] = static_cast<long long>(reinterpret_cast<uintptr_t>(collector_.brick_at(keys[lane]).free_bits));
    // From registers, not reloaded from the scalar stores (see LaneBricks::look_up_missed).
    free_bits_ = _mm256_mask_mov_epi64(free_bits_, missed, _mm256_setr_epi64x(found[0], found[1], found[2], found[3]));
  }

  KeyCollector& collector_;
  /// Each lane's brick (key >> 3 per field; no key's brick at first) and its free words.
  __m256i brick_key_;
  __m256i free_bits_;
  __m256i sink_address_;
};

}  // namespace octoray::detail
