// SPDX-License-Identifier: BSD-3-Clause
// In-place insertPointCloud into a user's octomap::OcTree: OctoMap's own call against
// OctomapBackend, side by side in one binary, on the Ouster scans at 0.1 m and the KITTI
// scans at 0.2 m (max range 30 m). Each iteration maps all scans of a set into a fresh
// tree; the trees are freed outside the timed part.
#include "bench_data.hpp"

#include <octoray/io.hpp>
#include <octoray/octomap_backend.hpp>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace octoray::bench {
namespace {

struct CloudSet {
  std::vector<octomap::Pointcloud> clouds;
  std::vector<octomap::point3d> origins;
  double resolution_m;
  double max_range_m;
};

CloudSet cloud_set(const std::vector<Scan>& scans, double resolution_m, double max_range_m) {
  CloudSet set{{}, {}, resolution_m, max_range_m};
  for (const Scan& scan : scans) {
    octomap::Pointcloud& cloud = set.clouds.emplace_back();
    cloud.reserve(scan.points_world.size());
    for (const auto& p : scan.points_world) cloud.push_back(p.x(), p.y(), p.z());
    set.origins.emplace_back(scan.origin_world.x(), scan.origin_world.y(), scan.origin_world.z());
  }
  return set;
}

const std::vector<Scan>& kitti_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> result;
    for (const char* name : {"000000.bin", "000001.bin", "000002.bin"}) {
      const auto source = open_scan_source(std::string(OCTORAY_BENCH_DATA_DIR) + "/kitti-00/" + name);
      while (auto scan = source->next()) result.push_back(std::move(*scan));
    }
    return result;
  }();
  return scans;
}

const CloudSet& ouster_10cm() {
  static const CloudSet set = cloud_set(ouster_scans(), 0.1, 30.0);
  return set;
}
const CloudSet& kitti_20cm() {
  static const CloudSet set = cloud_set(kitti_scans(), 0.2, 30.0);
  return set;
}

template <class Insert>
void run(benchmark::State& state, const CloudSet& set, Insert&& insert) {
  std::size_t nodes = 0;
  for (auto _ : state) {
    auto tree = std::make_unique<octomap::OcTree>(set.resolution_m);
    for (std::size_t i = 0; i < set.clouds.size(); ++i) insert(*tree, set.clouds[i], set.origins[i], set.max_range_m);
    state.PauseTiming();
    nodes = tree->size();
    tree.reset();
    state.ResumeTiming();
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}

void BM_OctomapInsertPointCloud(benchmark::State& state, const CloudSet* set) {
  run(state, *set, [](octomap::OcTree& tree, const octomap::Pointcloud& cloud, const octomap::point3d& origin,
                      double max_range_m) { tree.insertPointCloud(cloud, origin, max_range_m); });
}

void BM_OctorayInPlace(benchmark::State& state, const CloudSet* set) {
  OctomapBackend backend({Backend::tbb, 0, -1});
  run(state, *set,
      [&](octomap::OcTree& tree, const octomap::Pointcloud& cloud, const octomap::point3d& origin,
          double max_range_m) { backend.insert_point_cloud(tree, cloud, origin, max_range_m); });
}

void register_all() {
  for (const auto& [name, set] : {std::pair{"ouster_0.1m_30m", &ouster_10cm()}, std::pair{"kitti_0.2m_30m", &kitti_20cm()}}) {
    benchmark::RegisterBenchmark((std::string("OctomapInsertPointCloud/") + name).c_str(), BM_OctomapInsertPointCloud, set)
        ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("OctorayInPlace/tbb/") + name).c_str(), BM_OctorayInPlace, set)
        ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
  }
}

}  // namespace
}  // namespace octoray::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  octoray::bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
