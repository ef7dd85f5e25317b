// SPDX-License-Identifier: BSD-3-Clause
// The localization's ray casting and one particle-filter update in Debian's geb079.bt
// (0.08 m): 500 particles x 100 beams of a simulated 32 x 360 LiDAR, max range 15 m.
// BM_SerialCastRay is Octree::cast_ray in a loop; BM_RayCasterCast the same rays through
// RayCaster on 1 and 2 threads, each in two orders; BM_CastBackend them on the serial, tbb and
// vulkan backends side by side, the map's grid kept or rebuilt each batch; BM_FilterUpdate one
// ParticleFilter::update (motion, 50 000 casts, weights, resampling), BM_FilterUpdateBackend on
// each backend. Counters: rays_per_s, s_per_update.
#include <octoray/backend.hpp>
#include <octoray/io.hpp>
#include <octoray/localization.hpp>
#include <octoray/simulate.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <iostream>
#include <random>

namespace octoray::bench {
namespace {

constexpr const char* kGeb079 = "/usr/share/doc/liboctomap-dev/examples/data/geb079.bt";
constexpr int kParticles = 500;
constexpr int kBeams = 100;
constexpr double kMaxRange = 15.0;

const Octree& world() {
  static const Octree tree = [] {
    try {
      return read_tree(kGeb079, to_log_odds(MapConfig{}));
    } catch (const std::exception& error) {
      std::cerr << "localization_bench: " << error.what() << " (install liboctomap-dev)\n";
      std::exit(2);
    }
  }();
  return tree;
}

struct Log {
  std::vector<LocalizationScan> scans;
};

/// 20 scans along geb079's automatic path, the scans' poses as odometry.
const Log& log() {
  static const Log all = [] {
    LidarModel lidar;
    lidar.beams = 32;
    lidar.azimuths = 360;
    lidar.max_range_m = kMaxRange;
    lidar.range_noise_m = 0.02;
    LidarSimulator simulator(world(), lidar, 1);
    TrajectoryOptions path;
    path.scans = 20;
    path.sensor_height_m = 1.0;
    Log out;
    for (const SensorPose& pose : simulator.plan_trajectory(path))
      out.scans.push_back(LocalizationScan{pose_from_xyz_rpy(pose.position_m, {pose.roll_rad, pose.pitch_rad, pose.yaw_rad}),
                                           simulator.scan(pose).points_sensor});
    return out;
  }();
  return all;
}

/// The rays of one update: 100 beams of the first scan from 500 poses around its pose
/// (0.1 m, 2 degrees), as a tracking filter's cloud is spread; particle by particle, or beam
/// by beam as the filter casts them (neighbouring rays then walk nearly the same voxels).
const std::vector<Ray>& update_rays(bool beam_major = false) {
  static const std::vector<Ray> particle_major = [] {
    const LocalizationScan& scan = log().scans.front();
    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<Ray> out;
    const std::size_t stride = scan.points_sensor.size() / kBeams;
    for (int i = 0; i < kParticles; ++i) {
      const Eigen::Isometry3d pose =
          scan.T_world_sensor_odometry *
          pose_from_xyz_rpy({0.1 * normal(rng), 0.1 * normal(rng), 0.02 * normal(rng)}, {0.0, 0.0, 0.035 * normal(rng)});
      for (int b = 0; b < kBeams; ++b)
        out.push_back(Ray{pose.translation().cast<float>(),
                          (pose.linear() * scan.points_sensor[b * stride].cast<double>()).cast<float>()});
    }
    return out;
  }();
  static const std::vector<Ray> by_beam = [] {
    std::vector<Ray> out;
    for (int b = 0; b < kBeams; ++b)
      for (int i = 0; i < kParticles; ++i) out.push_back(particle_major[static_cast<std::size_t>(i * kBeams + b)]);
    return out;
  }();
  return beam_major ? by_beam : particle_major;
}

void set_ray_counters(benchmark::State& state, std::size_t rays) {
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SerialCastRay(benchmark::State& state) {
  const Octree& tree = world();
  const std::vector<Ray>& rays = update_rays(state.range(0) == 1);
  for (auto _ : state) {
    std::size_t hits = 0;
    for (const Ray& ray : rays) hits += tree.cast_ray(ray.origin_m, ray.direction, true, kMaxRange).hit;
    benchmark::DoNotOptimize(hits);
  }
  set_ray_counters(state, rays.size());
}

void BM_RayCasterCast(benchmark::State& state) {
  const Octree& tree = world();
  const std::vector<Ray>& rays = update_rays(state.range(1) == 1);
  RayCaster caster(static_cast<int>(state.range(0)));
  std::vector<RayHit> hits;
  for (auto _ : state) {
    caster.cast(tree, rays, true, kMaxRange, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  set_ray_counters(state, rays.size());
}

/// Backend 0 serial, 1 tbb (2 threads), 2 vulkan (on lavapipe: the CPU's cores).
Backend backend_of(benchmark::State& state, int argument) {
  const Backend backend = std::array{Backend::serial, Backend::tbb, Backend::vulkan}[state.range(argument)];
  state.SetLabel(std::string(to_string(backend)));
  if (!backend_available(backend)) state.SkipWithError(backend_unavailable_reason(backend).c_str());
  return backend;
}

/// The filter's casts on each backend, beam by beam. Grid kept (1): the caster was promised
/// the map is unchanged, so the voxel-class grid is built (and uploaded to the device)
/// once, before the timing; 0: every batch builds it (and uploads it) again.
void BM_CastBackend(benchmark::State& state) {
  const Backend backend = backend_of(state, 0);
  if (!backend_available(backend)) return;
  const Octree& tree = world();
  const std::vector<Ray>& rays = update_rays(true);
  RayCaster caster(RayCasterOptions{backend, 2, -1});
  if (state.range(1) == 1) caster.assume_unchanged(tree);
  std::vector<RayHit> hits;
  caster.cast(tree, rays, true, kMaxRange, hits);  // builds what a kept grid keeps
  for (auto _ : state) {
    caster.cast(tree, rays, true, kMaxRange, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  set_ray_counters(state, rays.size());
}

LocalizationOptions update_options(int threads, Backend backend) {
  LocalizationOptions options;
  options.particles = kParticles;
  options.beams = kBeams;
  options.beam.max_range_m = kMaxRange;
  options.threads = threads;
  options.backend = backend;
  return options;
}

void run_updates(benchmark::State& state, ParticleFilter& filter) {
  const std::vector<LocalizationScan>& scans = log().scans;
  std::size_t next = 0;
  for (auto _ : state) {
    if (next % scans.size() == 0) {  // back to the start of the log: a fresh cloud
      state.PauseTiming();
      filter.initialize(scans.front().T_world_sensor_odometry, InitialSpread{});
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(filter.update(scans[next++ % scans.size()]));
  }
  state.counters["s_per_update"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate |
                                                               benchmark::Counter::kInvert);
}

void BM_FilterUpdate(benchmark::State& state) {
  ParticleFilter filter(world(), update_options(static_cast<int>(state.range(0)), Backend::tbb));
  run_updates(state, filter);
}

/// One update with the casts on backend_of(0), tbb and vulkan on 2 threads.
void BM_FilterUpdateBackend(benchmark::State& state) {
  const Backend backend = backend_of(state, 0);
  if (!backend_available(backend)) return;
  ParticleFilter filter(world(), update_options(2, backend));
  run_updates(state, filter);
}

// Arguments: [threads,] ray order (0 particle by particle, 1 beam by beam).
BENCHMARK(BM_SerialCastRay)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RayCasterCast)->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FilterUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// Arguments: backend (0 serial, 1 tbb, 2 vulkan)[, grid kept].
BENCHMARK(BM_CastBackend)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FilterUpdateBackend)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace octoray::bench

BENCHMARK_MAIN();
