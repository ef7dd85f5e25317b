// SPDX-License-Identifier: BSD-3-Clause
// Each stage alone, beside OctoMap's equivalent in the same binary, so that a change's
// effect on one stage shows: stages 1-2 (traversal + dedup, together and apart) against
// computeUpdate's KeySets, stage 3 (tree merge) against updateNode over those KeySets,
// and the max-likelihood prune of .bt writing against OcTree's. MLS: mls_bench.cpp.
#include "bench_data.hpp"

#include "core/backend_table.hpp"
#include "core/key_collector.hpp"
#include "core/serial_stage.hpp"

#include <octoray/octree.hpp>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

namespace octoray::bench {
namespace {

constexpr double kResolution = 0.1;
constexpr double kMaxRange = 30.0;

octomap::Pointcloud to_cloud(const Scan& scan) {
  octomap::Pointcloud cloud;
  for (const auto& p : scan.points_world) cloud.push_back(p.x(), p.y(), p.z());
  return cloud;
}

octomap::point3d to_point(const Eigen::Vector3f& p) { return octomap::point3d(p.x(), p.y(), p.z()); }

void BM_OctoMapComputeUpdate(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  const octomap::Pointcloud cloud = to_cloud(scan);
  octomap::OcTree tree(kResolution);
  for (auto _ : state) {
    octomap::KeySet free_cells, occupied_cells;
    tree.computeUpdate(cloud, to_point(scan.origin_world), free_cells, occupied_cells, kMaxRange);
    benchmark::DoNotOptimize(free_cells.size());
  }
  state.counters["points/s"] = benchmark::Counter(double(scan.points_world.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_OctorayTraverseDedup(benchmark::State& state, Backend backend) {
  const Scan& scan = ouster_scans().front();
  const auto params = detail::make_traversal_params(kResolution, kMaxRange);
  auto stage = detail::make_update_stage(backend, params, 0, -1);
  detail::ScanUpdates updates;
  for (auto _ : state) {
    stage->compute(scan, updates);
    benchmark::DoNotOptimize(updates.updates.data());
  }
  state.counters["points/s"] = benchmark::Counter(double(scan.points_world.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps/s"] = benchmark::Counter(double(updates.counters.ray_steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["updates"] = double(updates.updates.size());
}

// Stage 1 alone: the walk, each key only counted.
void BM_OctorayTraverseOnly(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  const auto params = detail::make_traversal_params(kResolution, kMaxRange);
  uint64_t steps = 0;
  for (auto _ : state) {
    steps = 0;
    for (const auto& point : scan.points_world)
      detail::trace_point(scan.origin_world, point, params, [&](const Key&) { ++steps; }, [](const Key&) {});
    benchmark::DoNotOptimize(steps);
  }
  state.counters["steps/s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsIterationInvariantRate);
}

// Stage 2 alone: the scan's keys, recorded once, through the brick collector.
void BM_OctorayDedupOnly(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  const auto params = detail::make_traversal_params(kResolution, kMaxRange);
  std::vector<std::pair<Key, bool>> keys;
  for (const auto& point : scan.points_world)
    detail::trace_point(
        scan.origin_world, point, params, [&](const Key& k) { keys.emplace_back(k, false); },
        [&](const Key& k) { keys.emplace_back(k, true); });
  detail::KeyCollector collector;
  detail::UpdateList updates;
  for (auto _ : state) {
    collector.clear();
    updates.clear();
    for (const auto& [key, occupied] : keys) occupied ? collector.add_occupied(key) : collector.add_free(key);
    collector.extract_sorted(updates);
    benchmark::DoNotOptimize(updates.data());
  }
  state.counters["keys/s"] = benchmark::Counter(double(keys.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Max-likelihood + prune, as .bt writing does, on the one-scan tree.
void BM_OctoMapMaxLikelihoodPrune(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  octomap::OcTree tree(kResolution);
  tree.insertPointCloud(to_cloud(scan), to_point(scan.origin_world), kMaxRange, false, false);
  for (auto _ : state) {
    state.PauseTiming();
    octomap::OcTree copy(tree);
    state.ResumeTiming();
    copy.toMaxLikelihood();
    copy.prune();
    benchmark::DoNotOptimize(copy.size());
  }
}

void BM_OctorayMaxLikelihoodPrune(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  detail::ScanUpdates updates;
  detail::make_serial_stage(detail::make_traversal_params(kResolution, kMaxRange))->compute(scan, updates);
  Octree tree(kResolution, to_log_odds(config_at(kResolution, kMaxRange)));
  detail::apply_updates(tree, updates.updates, false);
  for (auto _ : state) {
    state.PauseTiming();
    Octree copy(tree);
    state.ResumeTiming();
    copy.to_max_likelihood();
    copy.prune();
    benchmark::DoNotOptimize(copy.node_count());
  }
}

void BM_OctoMapTreeUpdate(benchmark::State& state) {
  const Scan& scan = ouster_scans().front();
  const octomap::Pointcloud cloud = to_cloud(scan);
  octomap::KeySet free_cells, occupied_cells;
  octomap::OcTree(kResolution).computeUpdate(cloud, to_point(scan.origin_world), free_cells, occupied_cells, kMaxRange);
  for (auto _ : state) {
    octomap::OcTree tree(kResolution);
    for (const auto& key : free_cells) tree.updateNode(key, false, false);
    for (const auto& key : occupied_cells) tree.updateNode(key, true, false);
    benchmark::DoNotOptimize(tree.size());
  }
  state.counters["updates/s"] = benchmark::Counter(double(free_cells.size() + occupied_cells.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}

void BM_OctorayMerge(benchmark::State& state, bool parallel) {
  const Scan& scan = ouster_scans().front();
  detail::ScanUpdates updates;
  detail::make_serial_stage(detail::make_traversal_params(kResolution, kMaxRange))->compute(scan, updates);
  const MapConfig config = config_at(kResolution, kMaxRange);
  for (auto _ : state) {
    Octree tree(kResolution, to_log_odds(config));
    detail::apply_updates(tree, updates.updates, parallel);
    benchmark::DoNotOptimize(tree.empty());
  }
  state.counters["updates/s"] = benchmark::Counter(double(updates.updates.size()), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_OctoMapComputeUpdate)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_OctorayTraverseDedup, serial, Backend::serial)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OctorayTraverseDedup, tbb, Backend::tbb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctorayTraverseOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctorayDedupOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapTreeUpdate)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_OctorayMerge, serial, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OctorayMerge, tbb, true)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapMaxLikelihoodPrune)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctorayMaxLikelihoodPrune)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace octoray::bench

BENCHMARK_MAIN();
