// SPDX-License-Identifier: BSD-3-Clause
// Why lanes: one ray's walk chooses its axis by a data-dependent branch that mispredicts
// often, and its steps form one chain of dependent double additions. Four rays in one
// AVX2 register each take their step every iteration, the axis chosen by masks instead of
// branches. A key is kept as 16-bit fields x, y, z of a 64-bit lane, so a 16-bit add wraps
// exactly as the specification's uint16_t arithmetic. A lane whose ray ends takes the next
// walk that the feed (lane_feed.hpp) set up; points, rays, drops and steps are counted as
// in trace_points.
#include "core/ray_lanes.hpp"

#include "core/lane_feed.hpp"
#include "core/lane_step.hpp"
#include "core/lane_words.hpp"
#include "core/ray_lanes_avx512.hpp"
#include "core/trace_points.hpp"

#include <immintrin.h>

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace octoray::detail {

namespace {

constexpr int kLanes = 4;

/// For a mask of four lanes, the 32-bit indices that move the first ready walks, in
/// order, to its lanes' 64-bit places: the inverse of the feed's compression.
constexpr std::array<std::array<int32_t, 8>, 16> make_expand_order() {
  std::array<std::array<int32_t, 8>, 16> order{};
  for (int mask = 0; mask < 16; ++mask) {
    int walk = 0;
    for (int lane = 0; lane < kLanes; ++lane) {
      if (!((mask >> lane) & 1)) continue;
      order[mask][2 * lane] = 2 * walk;
      order[mask][2 * lane + 1] = 2 * walk + 1;
      ++walk;
    }
  }
  return order;
}
alignas(32) constexpr std::array<std::array<int32_t, 8>, 16> kExpandOrder = make_expand_order();

/// The lanes in registers.
struct Lanes {
  __m256d t_x, t_y, t_z, d_x, d_y, d_z, length;
  __m256i key, target, active, s_x, s_y, s_z;
};

/// The four walks at `field` moved by `order`, blended into `old` where `lanes` is all ones.
[[gnu::target("avx2")]] inline __m256i next_walks(__m256i old, const uint64_t* field, __m256i order, __m256i lanes) {
  const __m256i walks = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(field));
  return _mm256_blendv_epi8(old, _mm256_permutevar8x32_epi32(walks, order), lanes);
}

[[gnu::target("avx2")]] inline __m256d next_walks(__m256d old, const double* field, __m256i order, __m256i lanes) {
  const __m256i walks = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(field));
  return _mm256_blendv_pd(old, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(walks, order)),
                          _mm256_castsi256_pd(lanes));
}

/// Gives each lane all ones in `lanes` the next ready walk (an inactive one once the points
/// are used up); the other lanes keep theirs. Four ready walks from the feed, moved into
/// the lanes' places and blended in: no lane goes through memory.
[[gnu::target("avx2")]] inline void take_walks(Lanes& v, LaneFeed& feed, __m256i lanes) {
  if (feed.ready() < kLanes && !feed.used_up()) feed.fill();
  const int mask = _mm256_movemask_pd(_mm256_castsi256_pd(lanes));
  const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(kExpandOrder[mask].data()));
  const ReadyWalks& w = feed.walks;
  const std::size_t at = feed.taken();
  v.t_x = next_walks(v.t_x, w.t_max[0] + at, order, lanes);
  v.t_y = next_walks(v.t_y, w.t_max[1] + at, order, lanes);
  v.t_z = next_walks(v.t_z, w.t_max[2] + at, order, lanes);
  v.d_x = next_walks(v.d_x, w.t_delta[0] + at, order, lanes);
  v.d_y = next_walks(v.d_y, w.t_delta[1] + at, order, lanes);
  v.d_z = next_walks(v.d_z, w.t_delta[2] + at, order, lanes);
  v.length = next_walks(v.length, w.length + at, order, lanes);
  v.key = next_walks(v.key, w.key + at, order, lanes);
  v.target = next_walks(v.target, w.target + at, order, lanes);
  v.active = next_walks(v.active, w.active + at, order, lanes);
  v.s_x = next_walks(v.s_x, w.step[0] + at, order, lanes);
  v.s_y = next_walks(v.s_y, w.step[1] + at, order, lanes);
  v.s_z = next_walks(v.s_z, w.step[2] + at, order, lanes);
  feed.take(static_cast<std::size_t>(std::popcount(static_cast<unsigned>(mask))));
}

[[gnu::target("avx2")]] void trace_avx2(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                                        const TraversalParams& params, KeyCollector& collector,
                                        RayCounters& counters) {
  RayCounters run;
  LaneFeed feed(origin, points, params, run, collector);
  FreeWordLog log(collector);
  LaneWords steps(log);
  Lanes v{};
  take_walks(v, feed, _mm256_set1_epi64x(-1));
  __m256i step_counts = _mm256_setzero_si256();

  while (!_mm256_testz_si256(v.active, v.active)) {
    // walk_ray's step.
    LaneAxes axes;
    choose_axes(axes, v.t_x, v.t_y, v.t_z);
    take_step(v, axes);

    const __m256i at_target = _mm256_cmpeq_epi64(v.key, v.target);
    const __m256d t_min = _mm256_min_pd(_mm256_min_pd(v.t_x, v.t_y), v.t_z);
    const __m256d beyond = _mm256_cmp_pd(t_min, v.length, _CMP_GT_OQ);
    const __m256i done = _mm256_or_si256(at_target, _mm256_castpd_si256(beyond));
    // Each lane counts its steps (subtracting all ones adds 1).
    const __m256i emit_lanes = _mm256_andnot_si256(done, v.active);
    steps.add_free(v.key, emit_lanes);
    step_counts = _mm256_sub_epi64(step_counts, emit_lanes);
    const __m256i ending_lanes = _mm256_and_si256(done, v.active);
    if (!_mm256_testz_si256(ending_lanes, ending_lanes)) take_walks(v, feed, ending_lanes);
  }
  steps.finish();
  alignas(32) uint64_t lane_steps[kLanes];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lane_steps), step_counts);
  for (const uint64_t steps_of_lane : lane_steps) run.ray_steps += steps_of_lane;
  counters += run;
}

}  // namespace

bool ray_lanes_available() {
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}

bool lane_isa_available(LaneIsa isa) {
  static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512bw");
  switch (isa) {
    case LaneIsa::avx2: return ray_lanes_available();
    case LaneIsa::avx512: return avx512;
  }
  return false;
}

void trace_points_with_isa(LaneIsa isa, const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                           const TraversalParams& params, KeyCollector& collector, RayCounters& counters) {
  if (isa == LaneIsa::avx512) trace_avx512(origin, points, params, collector, counters);
  else trace_avx2(origin, points, params, collector, counters);
}

void trace_points_in_lanes(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                           const TraversalParams& params, KeyCollector& collector, RayCounters& counters) {
  // A bounding-box limit walks each ray back from its end: trace_points' scalar loop does it.
  if (params.bbx || !ray_lanes_available()) trace_points(origin, points, params, collector, counters);
  else if (lane_isa_available(LaneIsa::avx512)) trace_avx512(origin, points, params, collector, counters);
  else trace_avx2(origin, points, params, collector, counters);
}

}  // namespace octoray::detail
