// SPDX-License-Identifier: BSD-3-Clause
// Ray casting on the Ouster map (0.1 m, 30 m): OctoMap's OcTree::castRay in a loop (the
// baseline, same binary, on a copy of the same tree) against octoray's cast_ray and its
// parallel cast_rays. Rays: from each scan's origin toward its points, and in random
// directions from near the origins, max range 30 m, shuffled so that any prefix is a
// fair sample. Counter `s_per_ray`: wall time per ray (compare these, not iterations).
// `--write_rays=DIR` writes the map (DIR/map.ot) and the rays (DIR/rays.f32: origin xyz,
// direction xyz, float32 a ray) for bench/python_bench.py, instead of benchmarking.
#include "bench_data.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>
#include <octoray/octree.hpp>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string_view>

namespace octoray::bench {
namespace {

constexpr double kResolution = 0.1;
constexpr double kMaxRange = 30.0;
constexpr std::size_t kRays = 1000000;

const octomap::OcTree& ouster_octomap() {
  static const auto tree = ouster_map_10cm().to_octomap();
  return *tree;
}

const std::vector<Ray>& rays() {
  static const std::vector<Ray> all = [] {
    std::vector<Ray> out;
    const auto& scans = ouster_scans();
    for (const Scan& scan : scans)
      for (const auto& p : scan.points_world) out.push_back(Ray{scan.origin_world, p - scan.origin_world});
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    while (out.size() < kRays) {
      const Eigen::Vector3f origin =
          scans[out.size() % scans.size()].origin_world + Eigen::Vector3f(unit(rng), unit(rng), 0.3f * unit(rng));
      out.push_back(Ray{origin, Eigen::Vector3f(unit(rng), unit(rng), unit(rng))});
    }
    out.resize(kRays);
    std::shuffle(out.begin(), out.end(), rng);
    return out;
  }();
  return all;
}

octomap::point3d point(const Eigen::Vector3f& v) { return octomap::point3d(v.x(), v.y(), v.z()); }

void set_counters(benchmark::State& state, std::size_t count, std::size_t hits) {
  state.counters["s_per_ray"] = benchmark::Counter(static_cast<double>(count),
                                                   benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(count);
}

/// The benchmark compares equal answers only: octoray's hits must be OctoMap's. They come
/// from the whole batch, as BM_OctorayCastRays casts it (on a ClassGrid).
void check_same_answers(std::size_t count) {
  static bool checked = false;
  if (checked) return;
  const auto hits = ouster_map_10cm().cast_rays(rays(), false, kMaxRange);
  for (std::size_t i = 0; i < count; ++i) {
    const Ray& ray = rays()[i];
    octomap::point3d end;
    const bool hit = ouster_octomap().castRay(point(ray.origin_m), point(ray.direction), end, false, kMaxRange);
    if (hit != hits[i].hit || end.x() != hits[i].end_m.x() || end.y() != hits[i].end_m.y() || end.z() != hits[i].end_m.z()) {
      std::cerr << "query_bench: ray " << i << " differs from OctoMap's castRay\n";
      std::exit(1);
    }
  }
  checked = true;
}

void BM_OctoMapCastRay(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const octomap::OcTree& tree = ouster_octomap();
  check_same_answers(count);
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    octomap::point3d end;
    for (std::size_t i = 0; i < count; ++i)
      hits += tree.castRay(point(rays()[i].origin_m), point(rays()[i].direction), end, false, kMaxRange);
    benchmark::DoNotOptimize(hits);
  }
  set_counters(state, count, hits);
}

void BM_OctorayCastRay(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const Octree& tree = ouster_map_10cm();
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (std::size_t i = 0; i < count; ++i) hits += tree.cast_ray(rays()[i].origin_m, rays()[i].direction, false, kMaxRange).hit;
    benchmark::DoNotOptimize(hits);
  }
  set_counters(state, count, hits);
}

void BM_OctorayCastRays(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const Octree& tree = ouster_map_10cm();
  RayCaster caster(static_cast<int>(state.range(1)));
  std::vector<RayHit> hits;
  for (auto _ : state) {
    caster.cast(tree, std::span(rays()).first(count), false, kMaxRange, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  set_counters(state, count, static_cast<std::size_t>(std::count_if(hits.begin(), hits.end(), [](const RayHit& h) { return h.hit; })));
}

BENCHMARK(BM_OctoMapCastRay)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OctorayCastRay)->Arg(100000)->Arg(kRays)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OctorayCastRays)->Args({kRays, 1})->Args({kRays, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

/// The map and rays the benchmarks use, for another process to cast the same rays.
int write_rays(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  write_tree(ouster_map_10cm(), directory / "map.ot");
  std::ofstream out(directory / "rays.f32", std::ios::binary);
  for (const Ray& ray : rays()) {
    out.write(reinterpret_cast<const char*>(ray.origin_m.data()), 3 * sizeof(float));
    out.write(reinterpret_cast<const char*>(ray.direction.data()), 3 * sizeof(float));
  }
  if (!out.flush()) {
    std::cerr << "octoray: cannot write " << (directory / "rays.f32") << "\n";
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace octoray::bench

int main(int argc, char** argv) {
  constexpr std::string_view kWriteRays = "--write_rays=";
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]).starts_with(kWriteRays))
      return octoray::bench::write_rays(std::string_view(argv[i]).substr(kWriteRays.size()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
