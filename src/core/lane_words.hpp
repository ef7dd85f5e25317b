// SPDX-License-Identifier: BSD-3-Clause
// Stage 2 for the four AVX2 lanes, as lane_words_avx512.hpp does it for eight: each lane
// ORs its steps' free bits into a register word while it stays in one 64-bit word of a
// brick, and appends that word to a FreeWordLog when it steps out, the lanes leaving in a
// step moved into consecutive slots by one permute. No brick look-up and no scalar OR per
// step, where the old lanes gathered every lane's first probe and made four ORs.
#pragma once

#include "core/free_word_log.hpp"
#include "core/lane_bricks.hpp"

#include <immintrin.h>

#include <array>
#include <bit>
#include <cstdint>

namespace octoray::detail {

/// For a mask of four lanes, the 32-bit indices that move its lanes' 64-bit values, in
/// lane order, to the first places.
constexpr std::array<std::array<int32_t, 8>, 16> make_compress_order() {
  std::array<std::array<int32_t, 8>, 16> order{};
  for (int mask = 0; mask < 16; ++mask) {
    int place = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if (!((mask >> lane) & 1)) continue;
      order[mask][2 * place] = 2 * lane;
      order[mask][2 * place + 1] = 2 * lane + 1;
      ++place;
    }
  }
  return order;
}
alignas(32) inline constexpr std::array<std::array<int32_t, 8>, 16> kCompressOrder = make_compress_order();

/// The 64-bit lanes of `value` chosen by `mask`, moved in lane order to the first places.
[[gnu::target("avx2")]] inline __m256i compress(__m256i value, int mask) {
  return _mm256_permutevar8x32_epi32(value,
                                     _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompressOrder[mask].data())));
}

class LaneWords {
 public:
  static constexpr int kLanes = 4;
  static_assert(FreeWordLog::kStepSlots >= kLanes);

  /// `log` is outside this object, so that the object stays in registers.
  [[gnu::target("avx2")]] explicit LaneWords(FreeWordLog& log)
      : log_(log), word_key_(_mm256_set1_epi64x(static_cast<long long>(kNoWordKey))), bits_(_mm256_setzero_si256()) {}

  /// Sets the free bit of each key (16-bit fields x, y, z of a 64-bit lane) of the lanes
  /// that are all ones in `emit_lanes`.
  [[gnu::target("avx2")]] void add_free(__m256i key, __m256i emit_lanes) {
    const __m256i word_key = _mm256_srli_epi16(key, 2);
    const __m256i leaving = _mm256_andnot_si256(_mm256_cmpeq_epi64(word_key, word_key_), emit_lanes);
    // A lane holds no bits before its first step.
    const __m256i holding = _mm256_andnot_si256(_mm256_cmpeq_epi64(bits_, _mm256_setzero_si256()), leaving);
    append(_mm256_movemask_pd(_mm256_castsi256_pd(holding)));
    word_key_ = _mm256_blendv_epi8(word_key_, word_key, leaving);
    bits_ = _mm256_or_si256(_mm256_andnot_si256(leaving, bits_), _mm256_and_si256(emit_lanes, brick_bits(key).bit));
  }

  /// Appends every lane's word and writes the log into the bricks: the walk is over.
  [[gnu::target("avx2")]] void finish() {
    append(_mm256_movemask_pd(_mm256_castsi256_pd(
        _mm256_xor_si256(_mm256_cmpeq_epi64(bits_, _mm256_setzero_si256()), _mm256_set1_epi64x(-1)))));
    bits_ = _mm256_setzero_si256();
    log_.write_to_bricks();
  }

 private:
  [[gnu::target("avx2")]] void append(int lanes) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(log_.next_keys()), compress(word_key_, lanes));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(log_.next_bits()), compress(bits_, lanes));
    log_.append(static_cast<std::size_t>(std::popcount(static_cast<unsigned>(lanes))));
  }

  FreeWordLog& log_;
  /// Each lane's word (kNoWordKey before its first step) and the bits it set there.
  __m256i word_key_;
  __m256i bits_;
};

}  // namespace octoray::detail
