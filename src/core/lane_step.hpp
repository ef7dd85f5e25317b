// SPDX-License-Identifier: BSD-3-Clause
// One DDA step of four rays in AVX2 lanes, shared by the traversal walk (ray_lanes.cpp) and
// the cast walk (cast_lanes.cpp). Each lane makes the serial walk's comparisons and double
// additions in the same order, so every ray steps through the same keys.
#pragma once

#include <immintrin.h>

namespace octoray::detail {

/// Which axis each lane steps on, as all-ones lanes of one of the three.
struct LaneAxes {
  __m256d on_x, on_y, on_z;
};

/// x when t_x < t_y && t_x < t_z, else y when t_y < t_z, else z: the serial walks' choice,
/// ties included.
[[gnu::target("avx2")]] inline void choose_axes(LaneAxes& axes, __m256d t_x, __m256d t_y, __m256d t_z) {
  const __m256d x_lt_y = _mm256_cmp_pd(t_x, t_y, _CMP_LT_OQ);
  const __m256d x_lt_z = _mm256_cmp_pd(t_x, t_z, _CMP_LT_OQ);
  const __m256d y_lt_z = _mm256_cmp_pd(t_y, t_z, _CMP_LT_OQ);
  axes.on_x = _mm256_and_pd(x_lt_y, x_lt_z);
  axes.on_y = _mm256_andnot_pd(x_lt_y, y_lt_z);
  axes.on_z = _mm256_andnot_pd(_mm256_or_pd(axes.on_x, axes.on_y), _mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
}

/// Takes each lane's step on its axis: t += delta there, and the axis's 16-bit key field +=
/// its step (a lanes struct with t_x.., d_x.., s_x.. and key, as both walks keep them).
template <class Lanes>
[[gnu::target("avx2")]] inline void take_step(Lanes& v, const LaneAxes& axes) {
  // Adding +0.0 leaves the other axes' t as they are (t is never NaN); z, chosen when
  // neither x nor y is, keeps its old t by a blend instead (one instruction fewer).
  v.t_x = _mm256_add_pd(v.t_x, _mm256_and_pd(axes.on_x, v.d_x));
  v.t_y = _mm256_add_pd(v.t_y, _mm256_and_pd(axes.on_y, v.d_y));
  v.t_z = _mm256_blendv_pd(_mm256_add_pd(v.t_z, v.d_z), v.t_z, _mm256_or_pd(axes.on_x, axes.on_y));
  const __m256i step = _mm256_blendv_epi8(_mm256_blendv_epi8(v.s_z, v.s_y, _mm256_castpd_si256(axes.on_y)), v.s_x,
                                          _mm256_castpd_si256(axes.on_x));
  v.key = _mm256_add_epi16(v.key, step);
}

}  // namespace octoray::detail
