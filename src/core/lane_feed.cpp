// SPDX-License-Identifier: BSD-3-Clause
// Four points a step: floats in the four lanes of an SSE register, doubles in the four of
// an AVX register. Each lane makes ray_keys.hpp's operations for its point in the same
// precision and order (AVX2 alone, without FMA, never contracts them), so each walk is
// bit for bit start_ray_with_keys' RayWalk. A hit ray's direction is its offset, whose
// norm ray_end took: only a cut ray takes a second norm.
#include "core/lane_feed.hpp"

#include "core/lane_bricks.hpp"
#include "core/lane_words.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <limits>

namespace octoray::detail {

namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are read as packed x, y, z floats");

[[gnu::target("avx2")]] inline __m256d widen_mask(__m128 mask) {
  return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_castps_si128(mask)));
}

[[gnu::target("avx2")]] inline __m128 narrow_mask(__m256d mask) {
  const __m256i even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  return _mm_castsi128_ps(_mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(mask), even)));
}

/// x*x + y*y + z*z in float, in that order, as octomap_norm sums it.
[[gnu::target("avx2")]] inline __m128 squared_norm(__m128 x, __m128 y, __m128 z) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z));
}

/// coord_to_key of four float coordinates: the keys, and all ones where in range.
struct AxisKeys {
  __m128i key;
  __m256d in_range;
};

[[gnu::target("avx2")]] inline AxisKeys coord_to_keys(__m128 coordinate_m, double inverse_resolution) {
  const __m256d scaled = _mm256_mul_pd(_mm256_set1_pd(inverse_resolution), _mm256_cvtps_pd(coordinate_m));
  const __m256d max = _mm256_set1_pd(kTreeMaxVal);
  const __m256d in_range = _mm256_and_pd(_mm256_cmp_pd(scaled, _mm256_sub_pd(_mm256_setzero_pd(), max), _CMP_GE_OQ),
                                         _mm256_cmp_pd(scaled, max, _CMP_LT_OQ));
  const __m128i floor = _mm256_cvttpd_epi32(_mm256_round_pd(scaled, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  const __m128i key = _mm_and_si128(_mm_add_epi32(floor, _mm_set1_epi32(kTreeMaxVal)), _mm_set1_epi32(0xFFFF));
  return {key, in_range};
}

/// Stores the 64-bit lanes of `value` chosen by `mask` at `out`, in lane order (four
/// slots written).
[[gnu::target("avx2")]] inline void store_compressed(void* out, __m256i value, int mask) {
  _mm256_storeu_si256(static_cast<__m256i*>(out), compress(value, mask));
}

[[gnu::target("avx2")]] inline void store_compressed(double* out, __m256d value, int mask) {
  store_compressed(static_cast<void*>(out), _mm256_castpd_si256(value), mask);
}

/// Sets the occupied bit of each key (16-bit fields x, y, z) of the lanes set in `lanes`.
/// Brick and bit in registers (brick_bits); a scan's consecutive points mostly share a
/// brick, `last` remembers it.
template <class LastBrick>
[[gnu::target("avx2")]] void add_occupied(KeyCollector& collector, LastBrick& last, __m256i key, int lanes) {
  alignas(32) uint64_t brick[4], word_offset[4], bit[4];
  const BrickBits bits = brick_bits(key);
  _mm256_store_si256(reinterpret_cast<__m256i*>(brick), _mm256_srli_epi16(key, 3));
  _mm256_store_si256(reinterpret_cast<__m256i*>(word_offset), bits.word_offset);
  _mm256_store_si256(reinterpret_cast<__m256i*>(bit), bits.bit);
  for (int lane = 0; lane < 4; ++lane) {
    if (!((lanes >> lane) & 1)) continue;
    if (brick[lane] != last.packed) {
      last.words = collector.brick_at(brick[lane]).occupied_bits;
      last.packed = brick[lane];
    }
    last.words[word_offset[lane] / sizeof(uint64_t)] |= bit[lane];
  }
}

uint64_t pack_key(const Key& key) {
  return uint64_t{key.x} | (uint64_t{key.y} << 16) | (uint64_t{key.z} << 32);
}

}  // namespace

LaneFeed::LaneFeed(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                   const TraversalParams& params, RayCounters& run, KeyCollector& collector)
    : walks{},
      origin_(origin),
      origin_key_(point_to_key(origin, params.inverse_resolution)),
      origin_packed_(origin_key_ ? pack_key(*origin_key_) : 0),
      points_(points),
      params_(params),
      run_(run),
      collector_(collector),
      border_offset_{} {
  if (origin_key_) set_border_offsets(*origin_key_);
}

[[gnu::target("avx2")]] void LaneFeed::set_border_offsets(const Key& origin_key) {
  // In intrinsics: GCC 12 -O2/-O3, vectorising the scalar form of this loop, added some
  // axes' half voxel without its float cast (lane_feed_test caught it).
  const double resolution_m = params_.resolution_m;
  const __m128d half_voxel = _mm_cvtps_pd(_mm_cvtpd_ps(_mm_setr_pd(1 * resolution_m * 0.5, -1 * resolution_m * 0.5)));
  for (int axis = 0; axis < 3; ++axis) {
    const __m128d voxel_border = _mm_add_pd(_mm_set1_pd(key_to_coord(origin_key[axis], resolution_m)), half_voxel);
    _mm_storeu_pd(border_offset_[axis], _mm_sub_pd(voxel_border, _mm_set1_pd(origin_[axis])));
  }
}

void LaneFeed::keep_untaken() {
  const std::size_t kept = ready();
  for (std::size_t i = 0; i < kept; ++i) {
    const std::size_t from = taken_ + i;
    for (int axis = 0; axis < 3; ++axis) {
      walks.t_max[axis][i] = walks.t_max[axis][from];
      walks.t_delta[axis][i] = walks.t_delta[axis][from];
      walks.step[axis][i] = walks.step[axis][from];
    }
    walks.length[i] = walks.length[from];
    walks.key[i] = walks.key[from];
    walks.target[i] = walks.target[from];
    walks.active[i] = walks.active[from];
  }
  count_ = kept;
  taken_ = 0;
}

void LaneFeed::fill() {
  keep_untaken();
  while (next_ < points_.size() && count_ + 4 <= ReadyWalks::kCapacity) {
    const std::size_t left = points_.size() - next_;
    if (left >= 4) {
      set_up_four(&points_[next_], 4);
      next_ += 4;
    } else {
      // Four readable points, the ones past the last not counted.
      Eigen::Vector3f last[4] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(),
                                 Eigen::Vector3f::Zero()};
      std::copy(points_.begin() + static_cast<std::ptrdiff_t>(next_), points_.end(), last);
      set_up_four(last, static_cast<int>(left));
      next_ = points_.size();
    }
  }
  std::fill(walks.active + count_, walks.active + count_ + ReadyWalks::kPastLast, 0);
}

[[gnu::target("avx2")]] void LaneFeed::set_up_four(const Eigen::Vector3f* points, int point_count) {
  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3 into x, y and z of the four points.
  const float* xyz = points->data();
  const __m128 a = _mm_loadu_ps(xyz), b = _mm_loadu_ps(xyz + 4), c = _mm_loadu_ps(xyz + 8);
  const __m128 p[3] = {
      _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b0100), c, 0b0010), _MM_SHUFFLE(1, 2, 3, 0)),
      _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b1001), c, 0b0100), _MM_SHUFFLE(2, 3, 0, 1)),
      _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b0010), c, 0b1001), _MM_SHUFFLE(3, 0, 1, 2))};
  const __m128 o[3] = {_mm_set1_ps(origin_.x()), _mm_set1_ps(origin_.y()), _mm_set1_ps(origin_.z())};

  // is_finite, and only the first point_count points.
  const __m128 magnitude_bits = _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF));
  const __m128 infinity = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 finite = _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_set1_epi32(point_count), _mm_setr_epi32(0, 1, 2, 3)));
  for (int axis = 0; axis < 3; ++axis)
    finite = _mm_and_ps(finite, _mm_cmp_ps(_mm_and_ps(p[axis], magnitude_bits), infinity, _CMP_LT_OQ));

  // ray_end: the point when within the max range, else cut there along the direction.
  __m128 offset[3];
  for (int axis = 0; axis < 3; ++axis) offset[axis] = _mm_sub_ps(p[axis], o[axis]);
  const __m256d norm = _mm256_sqrt_pd(_mm256_cvtps_pd(squared_norm(offset[0], offset[1], offset[2])));
  __m256d hit = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  if (params_.max_range_m >= 0.0) hit = _mm256_cmp_pd(norm, _mm256_set1_pd(params_.max_range_m), _CMP_LE_OQ);
  const __m256d finite_wide = widen_mask(finite);
  __m128 end[3] = {p[0], p[1], p[2]};
  __m128 direction[3] = {offset[0], offset[1], offset[2]};  // end - origin, a hit ray's offset
  __m256d length_wide = norm;
  if (_mm256_movemask_pd(_mm256_andnot_pd(hit, finite_wide)) != 0) {
    const __m128 hit_narrow = narrow_mask(hit);
    const __m128 divide = narrow_mask(_mm256_cmp_pd(norm, _mm256_setzero_pd(), _CMP_GT_OQ));
    const __m128 norm_narrow = _mm256_cvtpd_ps(norm);
    const __m128 max_range = _mm_set1_ps(static_cast<float>(params_.max_range_m));
    for (int axis = 0; axis < 3; ++axis) {
      const __m128 unit = _mm_blendv_ps(offset[axis], _mm_div_ps(offset[axis], norm_narrow), divide);
      end[axis] = _mm_blendv_ps(_mm_add_ps(o[axis], _mm_mul_ps(unit, max_range)), p[axis], hit_narrow);
      direction[axis] = _mm_sub_ps(end[axis], o[axis]);
    }
    const __m256d cut_norm = _mm256_sqrt_pd(_mm256_cvtps_pd(squared_norm(direction[0], direction[1], direction[2])));
    length_wide = _mm256_blendv_pd(cut_norm, norm, hit);
  }

  // The end key, and what the ray is.
  AxisKeys end_key[3];
  for (int axis = 0; axis < 3; ++axis) end_key[axis] = coord_to_keys(end[axis], params_.inverse_resolution);
  const __m256d end_in_range = _mm256_and_pd(_mm256_and_pd(end_key[0].in_range, end_key[1].in_range), end_key[2].in_range);
  const __m256i wide_x = _mm256_cvtepu32_epi64(end_key[0].key);
  const __m256i wide_y = _mm256_cvtepu32_epi64(end_key[1].key);
  const __m256i wide_z = _mm256_cvtepu32_epi64(end_key[2].key);
  const __m256i target =
      _mm256_or_si256(_mm256_or_si256(wide_x, _mm256_slli_epi64(wide_y, 16)), _mm256_slli_epi64(wide_z, 32));
  const __m256d keys_in_range = origin_key_ ? end_in_range : _mm256_setzero_pd();
  const __m256d empty = _mm256_castsi256_pd(
      _mm256_cmpeq_epi64(target, _mm256_set1_epi64x(static_cast<long long>(origin_packed_))));
  const int finite_bits = _mm256_movemask_pd(finite_wide);
  const int dropped_bits = finite_bits & ~_mm256_movemask_pd(keys_in_range);
  const int walk_bits = finite_bits & _mm256_movemask_pd(_mm256_andnot_pd(empty, keys_in_range));
  const int occupied_bits = finite_bits & _mm256_movemask_pd(_mm256_and_pd(hit, end_in_range));

  run_.rays += static_cast<uint64_t>(std::popcount(static_cast<unsigned>(finite_bits)));
  run_.non_finite_points += static_cast<uint64_t>(point_count - std::popcount(static_cast<unsigned>(finite_bits)));
  run_.dropped_rays += static_cast<uint64_t>(std::popcount(static_cast<unsigned>(dropped_bits)));
  if (occupied_bits != 0) add_occupied(collector_, occupied_brick_, target, occupied_bits);
  if (walk_bits == 0) return;
  // Every walk's first free key is the origin's: a set needs it once.
  if (!origin_added_) collector_.add_free(*origin_key_);
  origin_added_ = true;

  // start_ray_with_keys: the unit direction, each axis's step, t_max and t_delta.
  const __m128 length = _mm256_cvtpd_ps(length_wide);
  const __m256d max = _mm256_set1_pd(std::numeric_limits<double>::max());
  const __m256d resolution = _mm256_set1_pd(params_.resolution_m);
  const __m256d magnitude_wide = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
  // A local: the compiler cannot tell the stores into walks from count_.
  const std::size_t at = count_;
  for (int axis = 0; axis < 3; ++axis) {
    const __m128 unit = _mm_div_ps(direction[axis], length);
    const __m256d forward = widen_mask(_mm_cmp_ps(unit, _mm_setzero_ps(), _CMP_GT_OQ));
    const __m256d backward = widen_mask(_mm_cmp_ps(unit, _mm_setzero_ps(), _CMP_LT_OQ));
    const __m256d moves = _mm256_or_pd(forward, backward);
    const __m256d unit_wide = _mm256_cvtps_pd(unit);
    const __m256d border_offset = _mm256_blendv_pd(_mm256_set1_pd(border_offset_[axis][1]),
                                                   _mm256_set1_pd(border_offset_[axis][0]), forward);
    const __m256d t_max = _mm256_blendv_pd(max, _mm256_div_pd(border_offset, unit_wide), moves);
    const __m256d t_delta =
        _mm256_blendv_pd(max, _mm256_div_pd(resolution, _mm256_and_pd(unit_wide, magnitude_wide)), moves);
    const __m256i step = _mm256_or_si256(
        _mm256_and_si256(_mm256_castpd_si256(forward), _mm256_set1_epi64x(1ll << (16 * axis))),
        _mm256_and_si256(_mm256_castpd_si256(backward), _mm256_set1_epi64x(0xFFFFll << (16 * axis))));
    store_compressed(walks.t_max[axis] + at, t_max, walk_bits);
    store_compressed(walks.t_delta[axis] + at, t_delta, walk_bits);
    store_compressed(walks.step[axis] + at, step, walk_bits);
  }
  store_compressed(walks.length + at, _mm256_cvtps_pd(length), walk_bits);
  store_compressed(walks.target + at, target, walk_bits);
  const __m256i all_ones = _mm256_set1_epi64x(-1);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(walks.key + at),
                      _mm256_set1_epi64x(static_cast<long long>(origin_packed_)));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(walks.active + at), all_ones);
  const int walk_count = std::popcount(static_cast<unsigned>(walk_bits));
  count_ = at + static_cast<std::size_t>(walk_count);
  run_.ray_steps += static_cast<uint64_t>(walk_count);
}

}  // namespace octoray::detail
