// SPDX-License-Identifier: BSD-3-Clause
// Why lanes: one ray's walk chooses its axis by a data-dependent branch that mispredicts
// often, and its steps form one chain of dependent double additions. Four rays in one
// AVX2 register each take their step every iteration, the axis chosen by masks instead of
// branches. A key is kept as 16-bit fields x, y, z of a 64-bit lane, so a 16-bit add wraps
// exactly as the specification's uint16_t arithmetic. A lane whose ray ends takes the next
// point; points, rays, drops and steps are counted as in trace_points.
#include "core/ray_lanes.hpp"

#include "core/lane_bricks.hpp"
#include "core/lane_step.hpp"
#include "core/trace_points.hpp"

#include <immintrin.h>

#include <cstdint>

namespace octoray::detail {

namespace {

constexpr int kLanes = 4;

/// The lanes' state in memory, where a ray is loaded into a lane.
struct alignas(32) LaneState {
  double t[3][kLanes];
  double delta[3][kLanes];
  double length[kLanes];
  uint64_t key[kLanes];
  uint64_t target[kLanes];
  uint64_t step[3][kLanes];  ///< the axis's step (+1, -1 or 0) as a 16-bit field at the axis's place
  uint64_t active[kLanes];   ///< all ones while the lane walks a ray
};

uint64_t pack_key(const uint16_t key[3]) {
  return uint64_t{key[0]} | (uint64_t{key[1]} << 16) | (uint64_t{key[2]} << 32);
}

/// Feeds points to lanes: the scalar part of trace_points for each point, up to the walk.
class PointFeed {
 public:
  PointFeed(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points, const TraversalParams& params,
            RayCounters& run)
      : origin_(origin),
        origin_key_(point_to_key(origin, params.inverse_resolution)),
        points_(points),
        params_(params),
        run_(run) {}

  /// Loads the next ray that has a walk into `lane`, emitting its origin voxel and occupied
  /// endpoint through `cursor`; false when the points are used up. Compiled for AVX2 as
  /// the walk is: the keys' floor is then one instruction, not a software rounding.
  [[gnu::target("avx2")]] bool load(LaneState& state, int lane, KeyCollector::Cursor& cursor) {
    while (next_ < points_.size()) {
      const Eigen::Vector3f& point = points_[next_++];
      if (!is_finite(point)) {
        ++run_.non_finite_points;
        continue;
      }
      ++run_.rays;
      const RayEnd ray = ray_end(origin_, point, params_);
      // A hit ray ends at its point: its end key is the occupied key.
      const std::optional<Key> end_key = point_to_key(ray.end, params_.inverse_resolution);
      RayWalk walk;
      const RayStart start = start_ray_with_keys(origin_, ray.end, origin_key_, end_key, params_, walk);
      if (start == RayStart::dropped) ++run_.dropped_rays;
      if (ray.hit && end_key) cursor.add_occupied(*end_key);
      if (start != RayStart::walk) continue;
      // Every walk's first free key is the origin's: a set needs it once.
      if (!origin_added_) cursor.add_free(*origin_key_);
      origin_added_ = true;
      ++run_.ray_steps;
      for (int axis = 0; axis < 3; ++axis) {
        state.t[axis][lane] = walk.t_max[axis];
        state.delta[axis][lane] = walk.t_delta[axis];
        state.step[axis][lane] = uint64_t{static_cast<uint16_t>(walk.step[axis])} << (16 * axis);
      }
      state.length[lane] = walk.length;
      state.key[lane] = pack_key(walk.key);
      state.target[lane] = pack_key(walk.target);
      state.active[lane] = ~uint64_t{0};
      return true;
    }
    state.active[lane] = 0;
    return false;
  }

 private:
  const Eigen::Vector3f& origin_;
  const std::optional<Key> origin_key_;
  std::span<const Eigen::Vector3f> points_;
  const TraversalParams& params_;
  RayCounters& run_;
  std::size_t next_ = 0;
  bool origin_added_ = false;
};

/// The lanes in registers.
struct Lanes {
  __m256d t_x, t_y, t_z, d_x, d_y, d_z, length;
  __m256i key, target, active, s_x, s_y, s_z;
};

[[gnu::target("avx2")]] inline void load_lanes(Lanes& v, const LaneState& m) {
  v.t_x = _mm256_load_pd(m.t[0]), v.t_y = _mm256_load_pd(m.t[1]), v.t_z = _mm256_load_pd(m.t[2]);
  v.d_x = _mm256_load_pd(m.delta[0]), v.d_y = _mm256_load_pd(m.delta[1]), v.d_z = _mm256_load_pd(m.delta[2]);
  v.length = _mm256_load_pd(m.length);
  const auto* key = reinterpret_cast<const __m256i*>(m.key);
  const auto* target = reinterpret_cast<const __m256i*>(m.target);
  const auto* active = reinterpret_cast<const __m256i*>(m.active);
  v.key = _mm256_load_si256(key), v.target = _mm256_load_si256(target), v.active = _mm256_load_si256(active);
  v.s_x = _mm256_load_si256(reinterpret_cast<const __m256i*>(m.step[0]));
  v.s_y = _mm256_load_si256(reinterpret_cast<const __m256i*>(m.step[1]));
  v.s_z = _mm256_load_si256(reinterpret_cast<const __m256i*>(m.step[2]));
}

[[gnu::target("avx2")]] inline void store_lanes(const Lanes& v, LaneState& m) {
  _mm256_store_pd(m.t[0], v.t_x), _mm256_store_pd(m.t[1], v.t_y), _mm256_store_pd(m.t[2], v.t_z);
  _mm256_store_pd(m.delta[0], v.d_x), _mm256_store_pd(m.delta[1], v.d_y), _mm256_store_pd(m.delta[2], v.d_z);
  _mm256_store_pd(m.length, v.length);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.key), v.key);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.target), v.target);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.active), v.active);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.step[0]), v.s_x);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.step[1]), v.s_y);
  _mm256_store_si256(reinterpret_cast<__m256i*>(m.step[2]), v.s_z);
}

[[gnu::target("avx2")]] void trace_avx2(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                                        const TraversalParams& params, KeyCollector& collector,
                                        RayCounters& counters) {
  RayCounters run;
  PointFeed feed(origin, points, params, run);
  KeyCollector::Cursor ray_ends(collector);
  LaneBricks steps(collector);
  LaneState state{};
  for (int lane = 0; lane < kLanes; ++lane) feed.load(state, lane, ray_ends);
  Lanes v;
  load_lanes(v, state);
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
    // Nearly every step emits in some lane: no branch on it (lanes that do not emit write
    // to LaneBricks' sink), and each lane counts its steps (subtracting all ones adds 1).
    const __m256i emit_lanes = _mm256_andnot_si256(done, v.active);
    steps.add_free(v.key, emit_lanes);
    step_counts = _mm256_sub_epi64(step_counts, emit_lanes);
    const __m256i ending_lanes = _mm256_and_si256(done, v.active);
    if (!_mm256_testz_si256(ending_lanes, ending_lanes)) {
      const int ending = _mm256_movemask_pd(_mm256_castsi256_pd(ending_lanes));
      store_lanes(v, state);
      for (int lane = 0; lane < kLanes; ++lane)
        if ((ending >> lane) & 1) feed.load(state, lane, ray_ends);
      load_lanes(v, state);
    }
  }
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

void trace_points_in_lanes(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> points,
                           const TraversalParams& params, KeyCollector& collector, RayCounters& counters) {
  // A bounding-box limit walks each ray back from its end: trace_points' scalar loop does it.
  if (ray_lanes_available() && !params.bbx) trace_avx2(origin, points, params, collector, counters);
  else trace_points(origin, points, params, collector, counters);
}

}  // namespace octoray::detail
