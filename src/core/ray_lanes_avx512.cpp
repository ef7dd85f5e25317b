// SPDX-License-Identifier: BSD-3-Clause
// The ray lanes of ray_lanes.cpp with AVX-512: eight rays in 512-bit registers, 32 of which
// hold every lane and temporary (AVX2's 16 spill), and which lanes step on an axis, end or
// emit are mask registers, so choosing is a mask operation and a blend a masked add or move.
// Eight lanes take the loop's instructions and its chain of dependent steps once for twice
// the rays (a CPU that splits 512-bit operations in two still runs them at the same rate
// per element).
// Each lane still makes the specification's comparisons and double additions in its order:
// a masked add leaves the other axes' t exactly as they are.
// GCC 12 warns of the uninitialised source of the 512-bit intrinsics' own unmasked forms
// (GCC bug 105593, fixed in 13): the headers are included first, with the warning off.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include "core/ray_lanes_avx512.hpp"

#include "core/lane_words_avx512.hpp"
#include "core/lane_feed.hpp"

#include <bit>
#include <cstddef>
#include <cstdint>

namespace octoray::detail {

namespace {

constexpr int kLanes = 8;

/// The lanes in registers; `active` has a bit per lane with a walk.
struct Lanes {
  __m512d t_x, t_y, t_z, d_x, d_y, d_z, length;
  __m512i key, target, s_x, s_y, s_z;
  __mmask8 active;
};

/// Gives each lane in `lanes` the next ready walk (an inactive one once the points are used
/// up), by expanding loads: the feed's walks are in order, as the lanes take them.
[[gnu::target("avx2,avx512f,avx512dq,avx512bw"), gnu::always_inline]] inline void take_walks(
    Lanes& v, LaneFeed& feed, __mmask8 lanes) {
  if (feed.ready() < kLanes && !feed.used_up()) feed.fill();
  const ReadyWalks& w = feed.walks;
  const std::size_t at = feed.taken();
  v.t_x = _mm512_mask_expandloadu_pd(v.t_x, lanes, w.t_max[0] + at);
  v.t_y = _mm512_mask_expandloadu_pd(v.t_y, lanes, w.t_max[1] + at);
  v.t_z = _mm512_mask_expandloadu_pd(v.t_z, lanes, w.t_max[2] + at);
  v.d_x = _mm512_mask_expandloadu_pd(v.d_x, lanes, w.t_delta[0] + at);
  v.d_y = _mm512_mask_expandloadu_pd(v.d_y, lanes, w.t_delta[1] + at);
  v.d_z = _mm512_mask_expandloadu_pd(v.d_z, lanes, w.t_delta[2] + at);
  v.length = _mm512_mask_expandloadu_pd(v.length, lanes, w.length + at);
  v.key = _mm512_mask_expandloadu_epi64(v.key, lanes, w.key + at);
  v.target = _mm512_mask_expandloadu_epi64(v.target, lanes, w.target + at);
  v.s_x = _mm512_mask_expandloadu_epi64(v.s_x, lanes, w.step[0] + at);
  v.s_y = _mm512_mask_expandloadu_epi64(v.s_y, lanes, w.step[1] + at);
  v.s_z = _mm512_mask_expandloadu_epi64(v.s_z, lanes, w.step[2] + at);
  const __m512i active = _mm512_maskz_expandloadu_epi64(lanes, w.active + at);
  v.active = _kor_mask8(_kandn_mask8(lanes, v.active), _mm512_test_epi64_mask(active, active));
  feed.take(static_cast<std::size_t>(std::popcount(static_cast<unsigned>(lanes))));
}

}  // namespace

[[gnu::target("avx2,avx512f,avx512dq,avx512bw")]] void trace_avx512(
    const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points, const TraversalParams& params,
    KeyCollector& collector, RayCounters& counters) {
  RayCounters run;
  LaneFeed feed(origin, points, params, run, collector);
  FreeWordLog log(collector);
  LaneWordsAvx512 steps(log);
  Lanes v{};
  take_walks(v, feed, 0xFF);
  __m512i step_counts = _mm512_setzero_si512();
  const __m512i one = _mm512_set1_epi64(1);

  while (v.active != 0) {
    // walk_ray's step: x when t_x < t_y && t_x < t_z, else y when t_y < t_z, else z.
    const __mmask8 x_lt_y = _mm512_cmp_pd_mask(v.t_x, v.t_y, _CMP_LT_OQ);
    const __mmask8 on_x = _kand_mask8(x_lt_y, _mm512_cmp_pd_mask(v.t_x, v.t_z, _CMP_LT_OQ));
    const __mmask8 on_y = _kandn_mask8(x_lt_y, _mm512_cmp_pd_mask(v.t_y, v.t_z, _CMP_LT_OQ));
    const __mmask8 on_z = _knot_mask8(_kor_mask8(on_x, on_y));
    v.t_x = _mm512_mask_add_pd(v.t_x, on_x, v.t_x, v.d_x);
    v.t_y = _mm512_mask_add_pd(v.t_y, on_y, v.t_y, v.d_y);
    v.t_z = _mm512_mask_add_pd(v.t_z, on_z, v.t_z, v.d_z);
    const __m512i step = _mm512_mask_mov_epi64(_mm512_mask_mov_epi64(v.s_z, on_y, v.s_y), on_x, v.s_x);
    v.key = _mm512_add_epi16(v.key, step);

    const __m512d t_min = _mm512_min_pd(_mm512_min_pd(v.t_x, v.t_y), v.t_z);
    const __mmask8 done = _kor_mask8(_mm512_cmpeq_epi64_mask(v.key, v.target),
                                     _mm512_cmp_pd_mask(t_min, v.length, _CMP_GT_OQ));
    // Each lane counts its steps.
    const __mmask8 emit_lanes = _kandn_mask8(done, v.active);
    steps.add_free(v.key, emit_lanes);
    step_counts = _mm512_mask_add_epi64(step_counts, emit_lanes, step_counts, one);
    const __mmask8 ending_lanes = _kand_mask8(done, v.active);
    if (ending_lanes != 0) take_walks(v, feed, ending_lanes);
  }
  steps.finish();
  alignas(64) uint64_t lane_steps[kLanes];
  _mm512_store_si512(reinterpret_cast<__m512i*>(lane_steps), step_counts);
  for (const uint64_t steps_of_lane : lane_steps) run.ray_steps += steps_of_lane;
  counters += run;
}

}  // namespace octoray::detail
