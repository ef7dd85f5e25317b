// SPDX-License-Identifier: BSD-3-Clause
// Whole-scan insertion: OctoMap's insertPointCloud (the baseline, same binary) against
// octoray's backends on the bundled Ouster scans. Each iteration maps all scans into a
// fresh tree. Counters: points/s, and the map's heap bytes measured with mallinfo2.
#include "bench_data.hpp"

#include <octoray/mapper.hpp>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

namespace octoray::bench {
namespace {

void set_counters(benchmark::State& state, std::size_t points, std::size_t map_bytes) {
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["map_MB"] = static_cast<double>(map_bytes) / 1e6;
}

std::size_t total_points(const std::vector<Scan>& scans) {
  std::size_t points = 0;
  for (const Scan& scan : scans) points += scan.points_world.size();
  return points;
}

void BM_OctoMapInsert(benchmark::State& state, double resolution_m, double max_range_m) {
  const auto& scans = ouster_scans();
  std::vector<octomap::Pointcloud> clouds(scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i)
    for (const auto& p : scans[i].points_world) clouds[i].push_back(p.x(), p.y(), p.z());
  std::size_t map_bytes = 0;
  for (auto _ : state) {
    const std::size_t heap_before = heap_bytes_in_use();
    octomap::OcTree tree(resolution_m);
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const auto& o = scans[i].origin_world;
      tree.insertPointCloud(clouds[i], octomap::point3d(o.x(), o.y(), o.z()), max_range_m, false, false);
    }
    map_bytes = heap_bytes_in_use() - heap_before;
    benchmark::DoNotOptimize(tree.size());
    state.counters["memoryUsage_MB"] = static_cast<double>(tree.memoryUsage()) / 1e6;
  }
  set_counters(state, total_points(scans), map_bytes);
}

void BM_OctorayInsert(benchmark::State& state, Backend backend, int threads, double resolution_m, double max_range_m) {
  const auto& scans = ouster_scans();
  std::size_t map_bytes = 0;
  InsertStats stats;
  for (auto _ : state) {
    Mapper mapper(config_at(resolution_m, max_range_m), MapperOptions{backend, threads});
    for (const Scan& scan : scans) mapper.insert(scan);
    // The tree's own storage; the mapper's per-scan scratch buffers are not the map.
    map_bytes = mapper.tree().memory_bytes();
    stats = mapper.stats();
    benchmark::DoNotOptimize(mapper.tree().node_count());
  }
  set_counters(state, total_points(scans), map_bytes);
  state.counters["traverse_s"] = stats.traverse_s;
  state.counters["merge_s"] = stats.merge_s;
  state.counters["updates"] = static_cast<double>(stats.voxel_updates);
}

constexpr double kMaxRange = 30.0;

BENCHMARK_CAPTURE(BM_OctoMapInsert, ouster_10cm_30m, 0.1, kMaxRange)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctorayInsert, serial_ouster_10cm_30m, Backend::serial, 0, 0.1, kMaxRange)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctorayInsert, tbb1_ouster_10cm_30m, Backend::tbb, 1, 0.1, kMaxRange)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctorayInsert, tbb2_ouster_10cm_30m, Backend::tbb, 2, 0.1, kMaxRange)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctoMapInsert, ouster_20cm_30m, 0.2, kMaxRange)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctorayInsert, serial_ouster_20cm_30m, Backend::serial, 0, 0.2, kMaxRange)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_OctorayInsert, tbb2_ouster_20cm_30m, Backend::tbb, 2, 0.2, kMaxRange)
    ->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace octoray::bench

BENCHMARK_MAIN();
