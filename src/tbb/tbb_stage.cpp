// SPDX-License-Identifier: BSD-3-Clause
// TBB sibling of the serial stage: each thread traces a contiguous run of points into
// its own KeyCollector, four rays at a time in AVX2 lanes where the CPU has them; the
// bricks of all threads are then merged in Morton order. All of
// it runs in the stage's own task arena, so its thread count leaves other work alone.
#include "tbb/tbb_stage.hpp"

#include "core/huge_pages.hpp"
#include "core/key_collector.hpp"
#include "core/ray_lanes.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace octoray::detail {

namespace {

struct ThreadState {
  KeyCollector collector;
  RayCounters counters;
  bool used = false;
};

struct BrickRef {
  uint64_t code;
  const KeyCollector::Brick* brick;
};

class TbbStage final : public UpdateStage {
 public:
  TbbStage(const TraversalParams& params, int threads)
      : params_(params), arena_(threads > 0 ? threads : tbb::task_arena::automatic) {}

  void compute(const Scan& scan, ScanUpdates& out) override {
    if (!begin_scan(scan, out)) return;
    arena_.execute([&] {
      for (ThreadState& state : states_) {
        state.collector.clear();
        state.counters = {};
        state.used = false;
      }
      trace(scan);
      merge(out);
    });
  }

 private:
  void trace(const Scan& scan) {
    const auto& points = scan.points_world;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 2048), [&](const auto& range) {
      ThreadState& state = states_.local();
      state.used = true;
      trace_points_in_lanes(scan.origin_world, std::span(points).subspan(range.begin(), range.size()), params_,
                            state.collector, state.counters);
    });
  }

  void merge(ScanUpdates& out) {
    bricks_.clear();
    for (ThreadState& state : states_) {
      if (!state.used) continue;
      out.counters += state.counters;
      const auto codes = state.collector.brick_codes();
      for (std::size_t i = 0; i < codes.size(); ++i) bricks_.push_back({codes[i], &state.collector.brick(i)});
    }
    tbb::parallel_sort(bricks_.begin(), bricks_.end(),
                       [](const BrickRef& a, const BrickRef& b) { return a.code < b.code; });

    // Chunks of bricks start at a new brick code. Each chunk counts its updates, then
    // writes them at its offset in `out`: no per-chunk vectors, no copy.
    const std::size_t chunk_count = std::max<std::size_t>(1, std::min<std::size_t>(64, bricks_.size() / 256));
    std::vector<std::size_t> starts(chunk_count + 1, bricks_.size());
    for (std::size_t c = 0; c < chunk_count; ++c) {
      std::size_t s = bricks_.size() * c / chunk_count;
      while (s > 0 && s < bricks_.size() && bricks_[s].code == bricks_[s - 1].code) ++s;
      starts[c] = s;
    }
    std::vector<std::size_t> offsets(chunk_count + 1, 0);
    tbb::parallel_for(std::size_t{0}, chunk_count, [&](std::size_t c) {
      std::size_t count = 0;
      for_each_combined(starts[c], starts[c + 1], [&](uint64_t, const KeyCollector::Brick& brick) {
        count += brick_update_count(brick);
      });
      offsets[c + 1] = count;
    });
    for (std::size_t c = 0; c < chunk_count; ++c) offsets[c + 1] += offsets[c];
    reserve_with_huge_pages(out.updates, offsets[chunk_count]);
    out.updates.resize(offsets[chunk_count]);
    tbb::parallel_for(std::size_t{0}, chunk_count, [&](std::size_t c) {
      VoxelUpdate* end = out.updates.data() + offsets[c];
      for_each_combined(starts[c], starts[c + 1], [&](uint64_t code, const KeyCollector::Brick& brick) {
        end = emit_brick_updates(code, brick, end);
      });
    });
  }

  /// Calls `f(code, brick)` for each brick code in bricks_[first, last), the bricks of all
  /// threads with that code OR-ed together.
  template <class F>
  void for_each_combined(std::size_t first, std::size_t last, F&& f) const {
    for (std::size_t i = first; i < last;) {
      std::size_t j = i + 1;
      if (j == last || bricks_[j].code != bricks_[i].code) {
        f(bricks_[i].code, *bricks_[i].brick);  // one thread's brick alone: no copy
        i = j;
        continue;
      }
      KeyCollector::Brick combined = *bricks_[i].brick;
      for (; j < last && bricks_[j].code == bricks_[i].code; ++j) {
        for (int w = 0; w < 8; ++w) {
          combined.free_bits[w] |= bricks_[j].brick->free_bits[w];
          combined.occupied_bits[w] |= bricks_[j].brick->occupied_bits[w];
        }
      }
      f(bricks_[i].code, combined);
      i = j;
    }
  }

  TraversalParams params_;
  tbb::task_arena arena_;
  tbb::enumerable_thread_specific<ThreadState> states_;
  std::vector<BrickRef> bricks_;
};

}  // namespace

std::unique_ptr<UpdateStage> make_tbb_stage(const TraversalParams& params, int threads) {
  return std::make_unique<TbbStage>(params, threads);
}

}  // namespace octoray::detail
