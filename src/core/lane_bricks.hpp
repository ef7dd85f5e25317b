// SPDX-License-Identifier: BSD-3-Clause
// Where four keys' bits lie in their KeyCollector bricks, in AVX2 registers: the word of the
// brick and the bit, found without unpacking the keys (the lane feed's occupied keys; the
// AVX2 lanes' free bits, whose word's bit is the same bit).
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

}  // namespace octoray::detail
