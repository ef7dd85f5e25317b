// SPDX-License-Identifier: BSD-3-Clause
// The copy between octoray::Octree and octomap::OcTree, both ways, on the Ouster map at
// 0.1 m / 30 m (built once by the Mapper). OctoMap's own deep copy of the same tree, in
// the same binary, is a reference: the cost of allocating that many OctoMap nodes.
#include "bench_data.hpp"

#include <octoray/mapper.hpp>
#include <octoray/octree.hpp>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <malloc.h>

#include <memory>
#include <sstream>

namespace octoray::bench {
namespace {

constexpr double kResolution = 0.1;

// Arguments: threads (a task arena of that many, the copy's parallel work runs in it) and
// "cold": 1 gives memory freed after each copy back to the system, so the next copy pays
// first-touch page faults as a program's first copy does; 0 reuses the warm heap.
void release_freed_memory(const benchmark::State& state) {
  if (state.range(1) == 1) malloc_trim(0);
}

void set_counters(benchmark::State& state) {
  state.counters["nodes/s"] = benchmark::Counter(static_cast<double>(ouster_map_10cm().node_count()),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ToOctomap(benchmark::State& state) {
  const Octree& tree = ouster_map_10cm();
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::unique_ptr<octomap::OcTree> copy;
    arena.execute([&] { copy = tree.to_octomap(); });
    benchmark::DoNotOptimize(copy->size());
    state.PauseTiming();  // freeing OctoMap's nodes is the caller's cost, not the copy's
    copy.reset();
    release_freed_memory(state);
    state.ResumeTiming();
  }
  set_counters(state);
}

// The map as OctoMap's own .ot reader builds it (nodes allocated in pre-order), the same
// in every build of this benchmark, whatever to_octomap does.
std::unique_ptr<octomap::OcTree> read_by_octomap(const Octree& tree) {
  std::stringstream nodes;
  tree.for_each_node_preorder([&](const PreorderNode& n) {
    nodes.write(reinterpret_cast<const char*>(&n.log_odds), sizeof(float));
    nodes.put(static_cast<char>(n.child_mask));
  });
  auto source = std::make_unique<octomap::OcTree>(tree.resolution_m());
  source->readData(nodes);
  return source;
}

void BM_FromOctomap(benchmark::State& state) {
  const std::unique_ptr<octomap::OcTree> source = read_by_octomap(ouster_map_10cm());
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Octree copy(kResolution, LogOddsParams{});
    arena.execute([&] { copy = Octree::from_octomap(*source); });
    benchmark::DoNotOptimize(copy.empty());
    state.PauseTiming();
    copy = Octree(kResolution, LogOddsParams{});
    release_freed_memory(state);
    state.ResumeTiming();
  }
  set_counters(state);
}

void BM_OctoMapCopy(benchmark::State& state) {
  const std::unique_ptr<octomap::OcTree> source = read_by_octomap(ouster_map_10cm());
  for (auto _ : state) {
    auto copy = std::make_unique<octomap::OcTree>(*source);
    benchmark::DoNotOptimize(copy->size());
    state.PauseTiming();
    copy.reset();
    release_freed_memory(state);
    state.ResumeTiming();
  }
  set_counters(state);
}

BENCHMARK(BM_ToOctomap)->ArgNames({"threads", "cold"})->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_FromOctomap)->ArgNames({"threads", "cold"})->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_OctoMapCopy)->ArgNames({"threads", "cold"})->ArgsProduct({{1}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace octoray::bench

BENCHMARK_MAIN();
