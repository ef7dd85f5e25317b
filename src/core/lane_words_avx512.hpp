// SPDX-License-Identifier: BSD-3-Clause
// Stage 2 for the eight AVX-512 lanes: each lane ORs its steps' free bits into a register
// word while it stays in one 64-bit word of a brick, and appends that word to a
// FreeWordLog when it steps out (about every fourth step), the lanes leaving in a step
// compressed into consecutive slots. A step costs register operations and two stores: no
// brick look-up (the gathers of eight lanes' first probes every step were the old loop's
// largest cost) and no scalar OR per lane.
// A lane's word outlives its ray: a lane's next ray often starts in the word where its last
// one began (a scan's rays fan out from one origin).
#pragma once

#include "core/free_word_log.hpp"

#include <immintrin.h>

#include <bit>
#include <cstdint>

namespace octoray::detail {

/// The bit of each key (16-bit fields x, y, z of a 64-bit lane) in its word: the Morton
/// index of the fields' low 2 bits (a byte shuffle spreads each field's bits to every third
/// bit, x, y, z interleaved as morton_code does), by a rotate, which reads it modulo 64.
[[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] inline __m512i word_bit(__m512i key) {
  const __m512i spread_table = _mm512_broadcast_i32x4(_mm_setr_epi8(0, 1, 8, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0));
  const __m512i spread =
      _mm512_shuffle_epi8(spread_table, _mm512_and_si512(key, _mm512_set1_epi64(0x0000000300030003)));
  const __m512i morton =
      _mm512_ternarylogic_epi64(spread, _mm512_srli_epi64(spread, 15), _mm512_srli_epi64(spread, 30), 0xFE);
  return _mm512_rolv_epi64(_mm512_set1_epi64(1), morton);
}

class LaneWordsAvx512 {
 public:
  static constexpr int kLanes = 8;
  static_assert(FreeWordLog::kStepSlots >= kLanes);

  /// `log` is outside this object, so that the object stays in registers.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw")]] explicit LaneWordsAvx512(FreeWordLog& log)
      : log_(log), word_key_(_mm512_set1_epi64(static_cast<long long>(kNoWordKey))), bits_(_mm512_setzero_si512()) {}

  /// Sets the free bit of each key (16-bit fields x, y, z of a 64-bit lane) of the lanes
  /// set in `emit_lanes`.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] void add_free(__m512i key,
                                                                                   __mmask8 emit_lanes) {
    const __m512i word_key = _mm512_srli_epi16(key, 2);
    const __mmask8 leaving = _mm512_mask_cmpneq_epi64_mask(emit_lanes, word_key, word_key_);
    // A lane holds no bits before its first step.
    append(_mm512_mask_test_epi64_mask(leaving, bits_, bits_));
    word_key_ = _mm512_mask_mov_epi64(word_key_, leaving, word_key);
    const __m512i kept = _mm512_maskz_mov_epi64(_knot_mask8(leaving), bits_);
    bits_ = _mm512_mask_or_epi64(kept, emit_lanes, kept, word_bit(key));
  }

  /// Appends every lane's word and writes the log into the bricks: the walk is over.
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw")]] void finish() {
    append(_mm512_test_epi64_mask(bits_, bits_));
    bits_ = _mm512_setzero_si512();
    log_.write_to_bricks();
  }

 private:
  [[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] void append(__mmask8 lanes) {
    _mm512_storeu_si512(log_.next_keys(), _mm512_maskz_compress_epi64(lanes, word_key_));
    _mm512_storeu_si512(log_.next_bits(), _mm512_maskz_compress_epi64(lanes, bits_));
    log_.append(static_cast<std::size_t>(std::popcount(static_cast<unsigned>(lanes))));
  }

  FreeWordLog& log_;
  /// Each lane's word (kNoWordKey before its first step) and the bits it set there.
  __m512i word_key_;
  __m512i bits_;
};

}  // namespace octoray::detail
