// SPDX-License-Identifier: BSD-3-Clause
// A point query on each map representation of the same scans (docs/representations.md):
// the octree's search, the dense grid's voxel, the height map's, the elevation map's and
// the MLS map's cell, the extended elevation class of the MLS cell, and the point cloud's
// nearest point (no structure: a scan of every point). Argument 0:
// the Ouster scans, 1: the KITTI scans; 0.2 m voxels and cells, 30 m max range. Queries
// are uniform in the scans' box; counter `s_per_query`: wall time per query.
#include "bench_data.hpp"

#include <octoray/elevation.hpp>
#include <octoray/height_map.hpp>
#include <octoray/io.hpp>
#include <octoray/mapper.hpp>
#include <octoray/mls.hpp>
#include <octoray/voxel_grid.hpp>

#include <benchmark/benchmark.h>

#include <limits>
#include <random>

namespace octoray::bench {
namespace {

constexpr double kResolution = 0.2;
constexpr double kMaxRange = 30.0;

struct Representations {
  std::vector<Scan> scans;
  std::vector<Eigen::Vector3f> points;  ///< the point cloud map: points within max range
  Octree tree{kResolution, LogOddsParams{}};
  std::optional<VoxelGridMapper> grid;
  std::optional<HeightMap> height;
  std::optional<MlsMap> mls;
  std::optional<ElevationMap> elevation;
  std::vector<Eigen::Vector3d> queries;
};

std::vector<Scan> kitti_scans() {
  std::vector<Scan> scans;
  for (const char* name : {"000000.bin", "000001.bin", "000002.bin"}) {
    const auto source = open_scan_source(std::string(OCTORAY_BENCH_DATA_DIR) + "/kitti-00/" + name);
    while (auto scan = source->next()) scans.push_back(std::move(*scan));
  }
  return scans;
}

const Representations& representations(int dataset) {
  static std::optional<Representations> built[2];
  std::optional<Representations>& r = built[dataset];
  if (r) return *r;
  r.emplace();
  r->scans = dataset == 0 ? ouster_scans() : kitti_scans();
  const MapConfig config = config_at(kResolution, kMaxRange);
  Mapper mapper(config, MapperOptions{Backend::tbb, 0});
  KeyBoxBuilder bounds(kResolution, kMaxRange);
  r->height.emplace(kResolution, kMaxRange);
  MlsConfig mls_config;
  mls_config.resolution_m = kResolution;
  mls_config.max_range_m = kMaxRange;
  r->mls.emplace(mls_config);
  r->elevation.emplace(kResolution);
  for (const Scan& scan : r->scans) {
    mapper.insert(scan);
    bounds.add(scan);
    r->height->insert(scan);
    r->mls->insert(scan);
    r->elevation->insert(to_measurements(scan, mls_config));
    for (const auto& p : scan.points_world)
      if (p.allFinite() && (p - scan.origin_world).norm() <= kMaxRange) r->points.push_back(p);
  }
  r->tree = mapper.tree();
  r->grid.emplace(config, *bounds.box(), MapperOptions{Backend::tbb, 0});
  for (const Scan& scan : r->scans) r->grid->insert(scan);
  const KeyBox box = *bounds.box();
  const Eigen::Vector3d low = r->tree.key_to_coord(box.min), high = r->tree.key_to_coord(box.max);
  std::mt19937 rng(1);
  for (int i = 0; i < 100000; ++i) {
    Eigen::Vector3d q;
    for (int axis = 0; axis < 3; ++axis) q[axis] = std::uniform_real_distribution<double>(low[axis], high[axis])(rng);
    r->queries.push_back(q);
  }
  return *r;
}

void per_query(benchmark::State& state, std::size_t queries) {
  state.counters["s_per_query"] = benchmark::Counter(static_cast<double>(queries),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void BM_OctreeSearch(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) benchmark::DoNotOptimize(r.tree.search(q));
  per_query(state, r.queries.size());
}

void BM_GridVoxel(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) {
      const auto key = r.tree.coord_to_key(q);
      benchmark::DoNotOptimize(key ? r.grid->grid().log_odds(*key) : std::nullopt);
    }
  per_query(state, r.queries.size());
}

void BM_HeightCell(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) benchmark::DoNotOptimize(r.height->at(q.x(), q.y()));
  per_query(state, r.queries.size());
}

void BM_MlsCell(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) benchmark::DoNotOptimize(r.mls->patches_at(q.x(), q.y()).size());
  per_query(state, r.queries.size());
}

void BM_ElevationCell(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) benchmark::DoNotOptimize(r.elevation->at(q.x(), q.y()));
  per_query(state, r.queries.size());
}

void BM_ExtendedCell(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  for (auto _ : state)
    for (const auto& q : r.queries) benchmark::DoNotOptimize(extended_cell(*r.mls, r.mls->cell_of(q.x(), q.y())));
  per_query(state, r.queries.size());
}

void BM_PointCloudNearest(benchmark::State& state) {
  const Representations& r = representations(int(state.range(0)));
  constexpr std::size_t kQueries = 200;  // each one reads every point
  for (auto _ : state)
    for (std::size_t i = 0; i < kQueries; ++i) {
      const Eigen::Vector3f q = r.queries[i].cast<float>();
      float best = std::numeric_limits<float>::infinity();
      for (const auto& p : r.points) best = std::min(best, (p - q).squaredNorm());
      benchmark::DoNotOptimize(best);
    }
  per_query(state, kQueries);
}

BENCHMARK(BM_OctreeSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridVoxel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeightCell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlsCell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElevationCell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtendedCell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointCloudNearest)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace octoray::bench

BENCHMARK_MAIN();
