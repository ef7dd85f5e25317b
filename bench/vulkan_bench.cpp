// SPDX-License-Identifier: BSD-3-Clause
// vulkan beside tbb and OctoMap (serial insertPointCloud) in one binary, on the Ouster
// scans: whole insertion (stages 1-3) per backend, and stages 1-2 alone. Counters give
// points/s, the ratio to OctoMap of the same run, and the stage breakdown (host wall
// time, and for vulkan the GPU time of each kernel from timestamp queries).
#include "core/backend_table.hpp"
#include "support/octomap_oracle.hpp"

#include <octoray/mapper.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>

namespace octoray {
namespace {

constexpr double kResolutionM = 0.1;
constexpr double kMaxRangeM = 30.0;

const std::vector<Scan>& ouster_scans() {
  static const std::vector<Scan> scans = [] {
    const char* path = std::getenv("OCTORAY_BENCH_GRAPH");  // another log, if given
    return test::load_graph_as_graph2tree(path ? path : test::test_data_dir() + "/ouster-os1-128/scans.graph");
  }();
  return scans;
}

std::size_t point_count(const std::vector<Scan>& scans) {
  std::size_t n = 0;
  for (const Scan& scan : scans) n += scan.points_world.size();
  return n;
}

MapConfig bench_config() {
  MapConfig config;
  config.resolution_m = kResolutionM;
  config.max_range_m = kMaxRangeM;
  return config;
}

double g_octomap_s = 0.0;  // seconds per log of the OctoMap run, registered first
std::unique_ptr<octomap::OcTree> g_octomap_tree;  // its tree, the reference for leaf checks

const octomap::OcTree& octomap_reference() {
  if (!g_octomap_tree) g_octomap_tree = test::octomap_map(ouster_scans(), bench_config());
  return *g_octomap_tree;
}

/// Leaves of `tree` that OctoMap's tree holds as a leaf of the same depth and bitwise
/// the same log-odds, over the larger leaf count: 1 when exact (a real GPU's double
/// division or sqrt may round differently from the CPU's).
double identical_leaf_fraction(const Octree& tree) {
  const octomap::OcTree& reference = octomap_reference();
  std::size_t identical = 0;
  tree.for_each_leaf([&](const Leaf& leaf) {
    const octomap::OcTreeKey key(leaf.key.x, leaf.key.y, leaf.key.z);
    const octomap::OcTreeNode* node = reference.search(key, static_cast<unsigned>(leaf.depth));
    if (node != nullptr && !reference.nodeHasChildren(node) && node->getLogOdds() == leaf.log_odds) ++identical;
  });
  return static_cast<double>(identical) /
         static_cast<double>(std::max<std::size_t>({tree.leaf_count(), reference.getNumLeafNodes(), 1}));
}

void report(benchmark::State& state, double seconds_per_log) {
  const auto points = static_cast<double>(point_count(ouster_scans()));
  state.counters["points_per_s"] = benchmark::Counter(points * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
  if (g_octomap_s > 0.0) state.counters["x_octomap"] = g_octomap_s / seconds_per_log;
}

void BM_OctoMapInsert(benchmark::State& state) {
  const auto& scans = ouster_scans();
  double total_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    auto tree = test::octomap_map(scans, bench_config());
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(tree->size());
    state.PauseTiming();
    g_octomap_tree = std::move(tree);
    state.ResumeTiming();
  }
  g_octomap_s = total_s / static_cast<double>(state.iterations());
  report(state, g_octomap_s);
}

void BM_MapperInsert(benchmark::State& state, Backend backend) {
  if (!backend_available(backend)) {
    state.SkipWithError(backend_unavailable_reason(backend).c_str());
    return;
  }
  const auto& scans = ouster_scans();
  InsertStats sum;
  double total_s = 0.0, identical = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto mapper = std::make_unique<Mapper>(bench_config(), MapperOptions{backend, 0, -1});
    state.ResumeTiming();
    const auto start = std::chrono::steady_clock::now();
    for (const Scan& scan : scans) mapper->insert(scan);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const InsertStats& s = mapper->stats();
    sum.traverse_s += s.traverse_s;
    sum.merge_s += s.merge_s;
    sum.device_traverse_s += s.device_traverse_s;
    sum.device_compact_s += s.device_compact_s;
    sum.voxel_updates = s.voxel_updates;
    state.PauseTiming();
    identical = identical_leaf_fraction(mapper->tree());
    mapper.reset();
    state.ResumeTiming();
  }
  const double n = static_cast<double>(state.iterations());
  report(state, total_s / n);
  state.counters["stage12_ms"] = 1e3 * sum.traverse_s / n;
  state.counters["merge_ms"] = 1e3 * sum.merge_s / n;
  state.counters["gpu_traverse_ms"] = 1e3 * sum.device_traverse_s / n;
  state.counters["gpu_compact_ms"] = 1e3 * sum.device_compact_s / n;
  state.counters["updates"] = static_cast<double>(sum.voxel_updates);
  state.counters["identical_leaves"] = identical;
}

void BM_UpdateStage(benchmark::State& state, Backend backend) {
  if (!backend_available(backend)) {
    state.SkipWithError(backend_unavailable_reason(backend).c_str());
    return;
  }
  const auto params = detail::make_traversal_params(kResolutionM, kMaxRangeM);
  auto stage = detail::make_update_stage(backend, params, 0, -1);
  detail::ScanUpdates updates;
  double gpu_traverse_s = 0.0, gpu_compact_s = 0.0;
  for (auto _ : state) {
    for (const Scan& scan : ouster_scans()) {
      stage->compute(scan, updates);
      gpu_traverse_s += updates.device_traverse_s;
      gpu_compact_s += updates.device_compact_s;
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(point_count(ouster_scans())) * n, benchmark::Counter::kIsRate);
  state.counters["gpu_traverse_ms"] = 1e3 * gpu_traverse_s / n;
  state.counters["gpu_compact_ms"] = 1e3 * gpu_compact_s / n;
}

BENCHMARK(BM_OctoMapInsert)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_MapperInsert, tbb, Backend::tbb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_MapperInsert, vulkan, Backend::vulkan)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_UpdateStage, tbb, Backend::tbb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_UpdateStage, vulkan, Backend::vulkan)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace octoray

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::string devices;
  for (const octoray::ComputeDevice& device : octoray::list_compute_devices())
    if (device.usable) devices += (devices.empty() ? "" : ", ") + device.name;
  benchmark::AddCustomContext("vulkan_device", devices.empty() ? "none" : devices);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
