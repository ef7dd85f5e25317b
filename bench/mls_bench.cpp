// SPDX-License-Identifier: BSD-3-Clause
// MLS update throughput: the bundled Ouster scans, and a generated scene of the paper's
// scale (45 M points over 299 x 147 m at 10 cm, Triebel et al. 2006: 73.33 MB).
//   octoray_mls_bench [benchmark flags]
//   octoray_mls_bench --write-ouster-mls=FILE   (the Ouster map within 40 m, for docs/)
#include "bench_data.hpp"

#include <octoray/mls.hpp>
#include <octoray/mls_io.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <iostream>
#include <random>
#include <string>

namespace octoray::bench {
namespace {

/// CPU seconds of all threads of the process: the work, whatever else shares the cores.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void report(benchmark::State& state, const MlsMap& map, std::size_t points) {
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(points);
  state.counters["cells"] = static_cast<double>(map.cell_count());
  state.counters["patches"] = static_cast<double>(map.patch_count());
  state.counters["map_MB"] = static_cast<double>(map.memory_bytes()) / 1e6;
}

void BM_MlsOuster(benchmark::State& state) {
  const auto backend = static_cast<MlsBackend>(state.range(0));
  const auto& scans = ouster_scans();
  std::size_t points = 0;
  for (const Scan& scan : scans) points += scan.points_world.size();
  std::optional<MlsMap> map;
  for (auto _ : state) {
    map.emplace();
    for (const Scan& scan : scans) map->insert(scan, backend);
  }
  report(state, *map, points);
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MlsOuster)->Arg(0)->Arg(1)->ArgNames({"parallel"})->Unit(benchmark::kMillisecond)->UseRealTime();

/// A LiDAR-like sweep over a 299 x 147 m site: rolling terrain, buildings (walls and
/// roofs), and overpasses whose decks give a second level. The sensor drives in rows.
class PaperScene {
 public:
  static constexpr float kWidth_m = 299.0f, kDepth_m = 147.0f;
  static constexpr std::size_t kScans = 450, kPointsPerScan = 100'000;

  Scan scan(std::size_t index) {
    const std::size_t rows = 5, per_row = kScans / rows;
    const std::size_t row = index / per_row, step = index % per_row;
    const float t = (static_cast<float>(step) + 0.5f) / static_cast<float>(per_row);
    const float x0 = (row % 2 == 0 ? t : 1.0f - t) * kWidth_m;
    const float y0 = (static_cast<float>(row) + 0.5f) * kDepth_m / rows;
    Scan scan;
    scan.origin_world = Eigen::Vector3f(x0, y0, terrain(x0, y0) + 1.8f);
    scan.points_world.reserve(kPointsPerScan);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    while (scan.points_world.size() < kPointsPerScan) {
      // Uniform in area within 30 m (the far field of a real sweep is sparser; this
      // keeps every cell of the site observed).
      const float r = 30.0f * std::sqrt(unit(rng_)), a = 6.2831853f * unit(rng_);
      const float x = x0 + r * std::cos(a), y = y0 + r * std::sin(a);
      if (x < 0 || x >= kWidth_m || y < 0 || y >= kDepth_m) continue;
      const float noise = 0.02f * (unit(rng_) - 0.5f);
      const float choice = unit(rng_);
      float z = terrain(x, y);
      if (on_wall(x, y)) z += 12.0f * unit(rng_);
      else if (in_building(x, y)) z += 12.0f;  // roof
      else if (under_deck(x, y) && choice < 0.4f) z += choice < 0.2f ? 5.0f : 5.4f;  // underside, top
      scan.points_world.emplace_back(x, y, z + noise);
    }
    return scan;
  }

 private:
  static float terrain(float x, float y) { return 1.5f * std::sin(x / 40.0f) + 0.8f * std::cos(y / 25.0f); }
  static bool in_building(float x, float y) {
    return std::fmod(x, 50.0f) > 30.0f && std::fmod(y, 49.0f) > 34.0f;
  }
  static bool on_wall(float x, float y) {
    const float u = std::fmod(x, 50.0f), v = std::fmod(y, 49.0f);
    return in_building(x, y) && (u < 30.3f || u > 49.7f || v < 34.3f || v > 48.7f);
  }
  static bool under_deck(float x, float y) { return std::fmod(x + 10.0f, 75.0f) < 12.0f && y > 20.0f && y < 100.0f; }
  std::mt19937 rng_{2006};
};

void BM_MlsPaperScale(benchmark::State& state) {
  std::size_t points = 0;
  double update_cpu_s = 0.0;
  std::optional<MlsMap> map;
  for (auto _ : state) {
    state.PauseTiming();
    map.emplace();
    PaperScene scene;
    points = 0;
    for (std::size_t i = 0; i < PaperScene::kScans; ++i) {
      const Scan scan = scene.scan(i);
      points += scan.points_world.size();
      state.ResumeTiming();
      const double cpu_start = process_cpu_s();
      map->insert(scan);
      update_cpu_s += process_cpu_s() - cpu_start;
      state.PauseTiming();
    }
    state.ResumeTiming();
  }
  report(state, *map, points);
  state.counters["update_cpu_s"] = update_cpu_s;
}
BENCHMARK(BM_MlsPaperScale)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace octoray::bench

int main(int argc, char** argv) {
  const std::string flag = "--write-ouster-mls=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], flag.c_str(), flag.size()) != 0) continue;
    octoray::MlsConfig config;
    config.max_range_m = 40.0;  // a few stray far returns would otherwise set the render's extent
    octoray::MlsMap map(config);
    for (const octoray::Scan& scan : octoray::bench::ouster_scans()) map.insert(scan);
    octoray::write_mls(map, argv[i] + flag.size());
    std::cout << "wrote " << argv[i] + flag.size() << "\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
