// SPDX-License-Identifier: BSD-3-Clause
// Why lanes: one ray's walk chooses its axis by a data-dependent branch that mispredicts
// often, and then asks its brick whether it is uniform. Four rays in one AVX2 register
// each take castRay's step every iteration, the axis chosen by masks, and their voxels'
// classes are gathered from the grid's table and mixed bricks without branches. Each lane
// keeps CastWalk's double arithmetic, so every ray gives castRay's answer; a ray is
// started (origin, aim) and ended by CastWalk's own scalar code.
#include "core/cast_lanes.hpp"

#include "core/cast_walk.hpp"
#include "core/lane_step.hpp"
#include "core/ray_lanes.hpp"

#include <immintrin.h>

#include <array>
#include <cstdint>
#include <optional>

namespace octoray::detail {

namespace {

constexpr int kLanes = 4;

/// Starts a cast of `ray` in `walk`: false when its origin already answers (walk.result()).
bool start_on_grid(const ClassGrid& grid, const CastQuery& query, const Ray& ray, CastWalk& walk) {
  const auto origin = walk.begin(query.resolution_m, query.occupied_log_odds, ray.origin_m, query.ignore_unknown);
  return origin && walk.visit(grid.at(origin->x, origin->y, origin->z)) && walk.aim(ray.direction, query.max_range_m);
}

}  // namespace

/// A step stays in its brick 7 times in 8 along an axis, so the brick
/// is looked up only when it changes.
void cast_on_grid_one_by_one(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays,
                             std::size_t begin, std::size_t end, std::vector<RayHit>& hits) {
  CastWalk walk;
  for (std::size_t i = begin; i < end; ++i) {
    if (start_on_grid(grid, query, rays[i], walk)) {
      const Key origin = walk.key();
      ClassGrid::Brick brick = grid.brick(origin.x, origin.y, origin.z);
      uint16_t brick_of[3] = {static_cast<uint16_t>(origin.x >> ClassGrid::kBrickShift),
                              static_cast<uint16_t>(origin.y >> ClassGrid::kBrickShift),
                              static_cast<uint16_t>(origin.z >> ClassGrid::kBrickShift)};
      while (walk.advance()) {
        const Key key = walk.key();
        const int axis = walk.last_axis();
        const auto moved_to = static_cast<uint16_t>(key[axis] >> ClassGrid::kBrickShift);
        if (moved_to != brick_of[axis]) {
          brick_of[axis] = moved_to;
          brick = grid.brick(key.x, key.y, key.z);
        }
        if (!walk.visit(brick.at(key.x, key.y, key.z))) break;
      }
    }
    hits[i] = walk.result();
  }
}

namespace {

uint64_t pack_fields(uint64_t x, uint64_t y, uint64_t z) {
  return (x & 0xFFFF) | ((y & 0xFFFF) << 16) | ((z & 0xFFFF) << 32);
}

/// The lanes' state in memory, where a ray is loaded into a lane. Keys, steps and edges
/// are 16-bit fields x, y, z of a 64-bit lane, so a 16-bit add wraps as uint16_t does.
struct alignas(32) LaneState {
  double t[3][kLanes];
  double delta[3][kLanes];
  double surely_in_range_t[kLanes];
  uint64_t key[kLanes];
  uint64_t step[3][kLanes];  ///< the axis's step (+1, -1 or 0) at the axis's field
  uint64_t edge[kLanes];     ///< per axis the key where a step would leave the key range
  uint64_t active[kLanes];   ///< all ones while the lane walks a ray
};

/// What a lane's ray needs outside the registers: where its answer goes and its range test.
struct LaneRay {
  std::size_t index = 0;
  Eigen::Vector3f origin_m = Eigen::Vector3f::Zero();
  double max_range_sq = 0.0;
};

/// Feeds rays to lanes, answering those that end at their origin on the way.
class RayFeed {
 public:
  RayFeed(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays, std::size_t begin,
          std::size_t end, std::vector<RayHit>& hits)
      : grid_(grid), query_(query), rays_(rays), next_(begin), end_(end), hits_(hits) {}

  /// Loads the next ray that steps into `lane`; false when the rays are used up.
  bool load(LaneState& state, int lane, LaneRay& ray) {
    while (next_ < end_) {
      const std::size_t i = next_++;
      CastWalk walk;
      if (!start_on_grid(grid_, query_, rays_[i], walk)) {
        hits_[i] = walk.result();
        continue;
      }
      const CastWalk::Dda dda = walk.dda();
      const Key key = walk.key();
      uint16_t edge[3];
      for (int axis = 0; axis < 3; ++axis) {
        state.t[axis][lane] = dda.t_max[axis];
        state.delta[axis][lane] = dda.t_delta[axis];
        state.step[axis][lane] = uint64_t{static_cast<uint16_t>(dda.step[axis])} << (16 * axis);
        // An axis without steps is never taken; its edge only has to differ from its key.
        edge[axis] = static_cast<uint16_t>(dda.step[axis] != 0 ? dda.last_key[axis] : key[axis] + 1);
      }
      state.surely_in_range_t[lane] = dda.surely_in_range_t;
      state.key[lane] = pack_fields(key.x, key.y, key.z);
      state.edge[lane] = pack_fields(edge[0], edge[1], edge[2]);
      state.active[lane] = ~uint64_t{0};
      ray = LaneRay{i, rays_[i].origin_m, dda.max_range_sq};
      return true;
    }
    state.active[lane] = 0;
    return false;
  }

 private:
  const ClassGrid& grid_;
  const CastQuery& query_;
  std::span<const Ray> rays_;
  std::size_t next_;
  std::size_t end_;
  std::vector<RayHit>& hits_;
};

Key unpack_key(uint64_t packed) {
  return Key{static_cast<uint16_t>(packed), static_cast<uint16_t>(packed >> 16), static_cast<uint16_t>(packed >> 32)};
}

/// What may end a lane's walk at this step, as movemask bits over the lanes.
struct LaneEnds {
  int at_edge, beyond_sure_range, occupied;
  int unknown;  ///< none when the cast ignores unknown voxels
};

/// The answer of a lane whose step `ends` flags: the key range's edge (at the key before the
/// step), out of range, occupied or unknown (at the key after it); nothing when it walks on.
std::optional<RayHit> lane_answer(int lane, const LaneEnds& ends, uint64_t key_before, uint64_t key,
                                  const LaneRay& ray, const CastQuery& query) {
  const auto bit = [lane](int bits) { return ((bits >> lane) & 1) != 0; };
  if (bit(ends.at_edge)) return CastWalk::end_at(unpack_key(key_before), false, query.resolution_m);
  const Key end = unpack_key(key);
  const uint16_t end_key[3] = {end.x, end.y, end.z};
  if (bit(ends.beyond_sure_range) && CastWalk::beyond_range(end_key, ray.origin_m, query.resolution_m, ray.max_range_sq))
    return CastWalk::end_at(end, false, query.resolution_m);
  if (bit(ends.occupied)) return CastWalk::end_at(end, true, query.resolution_m);
  if (bit(ends.unknown)) return CastWalk::end_at(end, false, query.resolution_m);
  return std::nullopt;
}

/// The lanes in registers.
struct Lanes {
  __m256d t_x, t_y, t_z, d_x, d_y, d_z, surely_in_range_t;
  __m256i key, s_x, s_y, s_z, edge, active;
};

[[gnu::target("avx2")]] inline __m256i load_words(const uint64_t* words) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(words));
}

[[gnu::target("avx2")]] inline void store_words(uint64_t* words, __m256i value) {
  _mm256_store_si256(reinterpret_cast<__m256i*>(words), value);
}

[[gnu::target("avx2")]] inline void load_lanes(Lanes& v, const LaneState& m) {
  v.t_x = _mm256_load_pd(m.t[0]), v.t_y = _mm256_load_pd(m.t[1]), v.t_z = _mm256_load_pd(m.t[2]);
  v.d_x = _mm256_load_pd(m.delta[0]), v.d_y = _mm256_load_pd(m.delta[1]), v.d_z = _mm256_load_pd(m.delta[2]);
  v.surely_in_range_t = _mm256_load_pd(m.surely_in_range_t);
  v.key = load_words(m.key), v.edge = load_words(m.edge), v.active = load_words(m.active);
  v.s_x = load_words(m.step[0]), v.s_y = load_words(m.step[1]), v.s_z = load_words(m.step[2]);
}

[[gnu::target("avx2")]] inline void store_lanes(const Lanes& v, LaneState& m) {
  _mm256_store_pd(m.t[0], v.t_x), _mm256_store_pd(m.t[1], v.t_y), _mm256_store_pd(m.t[2], v.t_z);
  _mm256_store_pd(m.delta[0], v.d_x), _mm256_store_pd(m.delta[1], v.d_y), _mm256_store_pd(m.delta[2], v.d_z);
  _mm256_store_pd(m.surely_in_range_t, v.surely_in_range_t);
  store_words(m.key, v.key), store_words(m.edge, v.edge), store_words(m.active, v.active);
  store_words(m.step[0], v.s_x), store_words(m.step[1], v.s_y), store_words(m.step[2], v.s_z);
}

/// The grid's layout as lane constants.
struct GridLanes {
  __m256i min, last, size_x, size_xy;
  const uint32_t* table;
  const uint64_t* mixed;
};

[[gnu::target("avx2")]] inline void set_grid_lanes(GridLanes& lanes, const ClassGrid::Layout& layout) {
  const auto fields = [](uint64_t x, uint64_t y, uint64_t z) { return static_cast<int64_t>(pack_fields(x, y, z)); };
  lanes.min = _mm256_set1_epi64x(fields(layout.min[0], layout.min[1], layout.min[2]));
  lanes.last = _mm256_set1_epi64x(fields(layout.size[0] - 1, layout.size[1] - 1, layout.size[2] - 1));
  lanes.size_x = _mm256_set1_epi64x(layout.size[0]);
  lanes.size_xy = _mm256_set1_epi64x(static_cast<int64_t>(uint64_t{layout.size[0]} * layout.size[1]));
  lanes.table = layout.table;
  lanes.mixed = layout.mixed;
}

[[gnu::target("avx2")]] inline int lane_bits(__m256i mask) { return _mm256_movemask_pd(_mm256_castsi256_pd(mask)); }

/// The VoxelClass of each lane's key, gathered where `lookup` is set (0, unknown, elsewhere):
/// unknown outside the grid, the table entry of a uniform brick, the voxel's 2 bits of a mixed one.
[[gnu::target("avx2")]] inline __m256i gather_classes(const GridLanes& grid, __m256i key, __m256i lookup) {
  const __m256i field = _mm256_set1_epi64x(0xFFFF);
  const __m256i seven = _mm256_set1_epi64x(7);
  const __m256i zero = _mm256_setzero_si256();
  // Brick offsets from the grid's corner, per 16-bit field; below the corner they wrap
  // past the last brick, so one unsigned comparison tells inside.
  const __m256i offset = _mm256_sub_epi16(_mm256_srli_epi16(key, ClassGrid::kBrickShift), grid.min);
  const __m256i within = _mm256_cmpeq_epi16(_mm256_min_epu16(offset, grid.last), offset);
  const __m256i inside = _mm256_and_si256(_mm256_cmpeq_epi64(within, _mm256_set1_epi64x(-1)), lookup);
  const __m256i o_x = _mm256_and_si256(offset, field);
  const __m256i o_y = _mm256_and_si256(_mm256_srli_epi64(offset, 16), field);
  const __m256i o_z = _mm256_and_si256(_mm256_srli_epi64(offset, 32), field);
  const __m256i index = _mm256_add_epi64(o_x, _mm256_add_epi64(_mm256_mul_epu32(o_y, grid.size_x), _mm256_mul_epu32(o_z, grid.size_xy)));
  const __m128i inside32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(inside, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
  const __m256i entry = _mm256_cvtepu32_epi64(
      _mm256_mask_i64gather_epi32(_mm_setzero_si128(), reinterpret_cast<const int*>(grid.table), index, inside32, 4));

  const __m256i mixed = _mm256_cmpgt_epi64(entry, _mm256_set1_epi64x(ClassGrid::kFirstMixed - 1));
  const __m256i voxel = _mm256_or_si256(
      _mm256_and_si256(key, seven),
      _mm256_or_si256(_mm256_slli_epi64(_mm256_and_si256(_mm256_srli_epi64(key, 16), seven), 3),
                      _mm256_slli_epi64(_mm256_and_si256(_mm256_srli_epi64(key, 32), seven), 6)));
  const __m256i word = _mm256_add_epi64(
      _mm256_slli_epi64(_mm256_sub_epi64(entry, _mm256_set1_epi64x(ClassGrid::kFirstMixed)), 4), _mm256_srli_epi64(voxel, 5));
  static_assert(ClassGrid::kWordsPerBrick == 16, "a mixed brick's first word is (entry - kFirstMixed) << 4");
  const __m256i words = _mm256_mask_i64gather_epi64(zero, reinterpret_cast<const long long*>(grid.mixed), word, mixed, 8);
  const __m256i bits = _mm256_and_si256(_mm256_srlv_epi64(words, _mm256_and_si256(_mm256_slli_epi64(voxel, 1), _mm256_set1_epi64x(63))),
                                        _mm256_set1_epi64x(3));
  return _mm256_blendv_epi8(entry, bits, mixed);
}

[[gnu::target("avx2")]] void cast_avx2(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays,
                                       std::size_t begin, std::size_t end, std::vector<RayHit>& hits) {
  RayFeed feed(grid, query, rays, begin, end, hits);
  LaneState state{};
  std::array<LaneRay, kLanes> lane_rays;
  for (int lane = 0; lane < kLanes; ++lane) feed.load(state, lane, lane_rays[lane]);
  Lanes v;
  load_lanes(v, state);
  GridLanes grid_v;
  set_grid_lanes(grid_v, grid.layout());
  const __m256i zero = _mm256_setzero_si256();
  const __m256i x_field = _mm256_set1_epi64x(0xFFFF), y_field = _mm256_set1_epi64x(0xFFFF0000);
  const __m256i z_field = _mm256_set1_epi64x(0xFFFF00000000);
  const __m256i occupied_class = _mm256_set1_epi64x(static_cast<int64_t>(VoxelClass::occupied));
  const __m256i unknown_class = _mm256_set1_epi64x(static_cast<int64_t>(VoxelClass::unknown));
  alignas(32) uint64_t keys_before[kLanes];
  alignas(32) uint64_t keys[kLanes];

  while (!_mm256_testz_si256(v.active, v.active)) {
    // CastWalk::advance: the t entered is the least of the three, that of the chosen axis;
    // the key range's edge is tested on that axis before the step.
    LaneAxes axes;
    choose_axes(axes, v.t_x, v.t_y, v.t_z);
    const __m256d entered_t = _mm256_min_pd(_mm256_min_pd(v.t_x, v.t_y), v.t_z);
    const __m256i axis_field = _mm256_or_si256(_mm256_or_si256(_mm256_and_si256(_mm256_castpd_si256(axes.on_x), x_field),
                                                               _mm256_and_si256(_mm256_castpd_si256(axes.on_y), y_field)),
                                               _mm256_and_si256(_mm256_castpd_si256(axes.on_z), z_field));
    const __m256i at_edge = _mm256_andnot_si256(
        _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_cmpeq_epi16(v.key, v.edge), axis_field), zero), v.active);
    const __m256i key_before = v.key;
    take_step(v, axes);

    const __m256i voxel_class = gather_classes(grid_v, v.key, v.active);
    const __m256i beyond = _mm256_and_si256(_mm256_castpd_si256(_mm256_cmp_pd(entered_t, v.surely_in_range_t, _CMP_GT_OQ)), v.active);
    const __m256i occupied = _mm256_and_si256(_mm256_cmpeq_epi64(voxel_class, occupied_class), v.active);
    const __m256i unknown = _mm256_and_si256(_mm256_cmpeq_epi64(voxel_class, unknown_class), v.active);
    const LaneEnds ends{lane_bits(at_edge), lane_bits(beyond), lane_bits(occupied),
                        query.ignore_unknown ? 0 : lane_bits(unknown)};
    const int asking = ends.at_edge | ends.beyond_sure_range | ends.occupied | ends.unknown;
    if (asking == 0) continue;

    store_lanes(v, state);
    store_words(keys_before, key_before);
    store_words(keys, v.key);
    for (int lane = 0; lane < kLanes; ++lane) {
      if (!((asking >> lane) & 1)) continue;
      const LaneRay& ray = lane_rays[lane];
      if (const auto answer = lane_answer(lane, ends, keys_before[lane], keys[lane], ray, query)) {
        hits[ray.index] = *answer;
        feed.load(state, lane, lane_rays[lane]);
      }
    }
    load_lanes(v, state);
  }
}

}  // namespace

void cast_on_grid(const ClassGrid& grid, const CastQuery& query, std::span<const Ray> rays, std::size_t begin,
                  std::size_t end, std::vector<RayHit>& hits) {
  // A grid without bricks (an empty tree) has nothing to gather from.
  const ClassGrid::Layout layout = grid.layout();
  if (ray_lanes_available() && layout.size[0] > 0) cast_avx2(grid, query, rays, begin, end, hits);
  else cast_on_grid_one_by_one(grid, query, rays, begin, end, hits);
}

}  // namespace octoray::detail
