// SPDX-License-Identifier: BSD-3-Clause
// TBB sibling of the serial stage: each thread traces a contiguous run of points into
// its own KeyCollector; the bricks of all threads are then merged in Morton order. All of
// it runs in the stage's own task arena, so its thread count leaves other work alone.
#include "tbb/tbb_stage.hpp"

#include "core/key_collector.hpp"
#include "core/trace_points.hpp"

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
      trace_points(scan.origin_world, std::span(points).subspan(range.begin(), range.size()), params_,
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

    // Each chunk of bricks emits into its own vector; chunks start at a new brick code.
    const std::size_t chunk_count = std::max<std::size_t>(1, std::min<std::size_t>(64, bricks_.size() / 256));
    std::vector<std::size_t> starts(chunk_count + 1, bricks_.size());
    for (std::size_t c = 0; c < chunk_count; ++c) {
      std::size_t s = bricks_.size() * c / chunk_count;
      while (s > 0 && s < bricks_.size() && bricks_[s].code == bricks_[s - 1].code) ++s;
      starts[c] = s;
    }
    chunks_.resize(chunk_count);
    tbb::parallel_for(std::size_t{0}, chunk_count, [&](std::size_t c) {
      std::vector<VoxelUpdate>& chunk = chunks_[c];
      chunk.clear();
      for (std::size_t i = starts[c]; i < starts[c + 1];) {
        KeyCollector::Brick combined = *bricks_[i].brick;
        std::size_t j = i + 1;
        for (; j < bricks_.size() && bricks_[j].code == bricks_[i].code; ++j) {
          for (int w = 0; w < 8; ++w) {
            combined.free_bits[w] |= bricks_[j].brick->free_bits[w];
            combined.occupied_bits[w] |= bricks_[j].brick->occupied_bits[w];
          }
        }
        emit_brick_updates(bricks_[i].code, combined, chunk);
        i = j;
      }
    });
    std::size_t total = 0;
    for (const auto& chunk : chunks_) total += chunk.size();
    out.updates.reserve(total);
    for (const auto& chunk : chunks_) out.updates.insert(out.updates.end(), chunk.begin(), chunk.end());
  }

  TraversalParams params_;
  tbb::task_arena arena_;
  tbb::enumerable_thread_specific<ThreadState> states_;
  std::vector<BrickRef> bricks_;
  std::vector<std::vector<VoxelUpdate>> chunks_;
};

}  // namespace

std::unique_ptr<UpdateStage> make_tbb_stage(const TraversalParams& params, int threads) {
  return std::make_unique<TbbStage>(params, threads);
}

}  // namespace octoray::detail
