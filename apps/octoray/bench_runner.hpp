// SPDX-License-Identifier: BSD-3-Clause
// `octoray bench`'s measurements: OctoMap's insertPointCloud and octoray's backends on the
// same scans in one process, each octoray map checked node for node against OctoMap's.
#pragma once

#include <octoray/backend.hpp>
#include <octoray/octree.hpp>
#include <octoray/scan.hpp>

#include <octomap/Pointcloud.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace octoray::cli {

/// The scans, held in memory once in both libraries' types so that reading is not timed.
struct BenchWorkload {
  std::vector<std::string> inputs;
  std::vector<Scan> scans;
  std::vector<octomap::Pointcloud> clouds;  ///< the same points, for insertPointCloud
  uint64_t points = 0;
};

BenchWorkload make_workload(std::vector<std::string> inputs, std::vector<Scan> scans);

struct BenchPlan {
  std::vector<double> resolutions_m{0.1};
  double max_range_m = -1.0;
  std::vector<Backend> backends;   ///< octoray backends; OctoMap always runs as the reference
  std::vector<int> thread_counts{0};  ///< for the parallel backends; 0: all cores
  int repeats = 3;
  /// Test hook: alters each octoray map before the check, so a test can prove that a
  /// wrong map fails the run. Never set by the CLI.
  std::function<void(Octree&)> alter_map_for_test;
};

/// One measured configuration; times are medians over the repeats.
struct BenchRow {
  std::string engine;   ///< "octomap" or "octoray"
  std::string backend;  ///< "serial", "tbb", "vulkan"
  int threads = 1;
  double resolution_m = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;       ///< process CPU time, all threads
  double traverse_s = -1.0;  ///< InsertStats stage 1+2; negative: not measured (OctoMap)
  double merge_s = -1.0;     ///< InsertStats stage 3
  uint64_t points = 0, rays = 0, ray_steps = 0, voxel_updates = 0;
  std::size_t nodes = 0;
  std::size_t map_bytes = 0;   ///< ours: Octree::memory_bytes; OctoMap: OcTree::memoryUsage
  std::size_t heap_bytes = 0;  ///< malloc'd bytes the run left allocated (tree and scratch)
  bool identical = true;       ///< every repeat's map equals OctoMap's (true for OctoMap)
  double speedup = 1.0;        ///< OctoMap serial wall time / this row's
  std::vector<double> wall_samples_s;
};

struct BenchResults {
  BenchPlan plan;
  std::vector<std::string> inputs;
  uint64_t scans = 0, points = 0;
  bool octomap_openmp = false;  ///< whether liboctomap runs insertPointCloud with OpenMP
  std::string cpu_model;        ///< /proc/cpuinfo's model name
  int hardware_threads = 0;
  double load_before = 0.0, load_after = 0.0;  ///< 1-minute load average around the runs
  std::vector<BenchRow> rows;
};

/// Runs every configuration `plan.repeats` times, interleaved (OctoMap, then each octoray
/// configuration, then again) so that load changes on a shared machine hit all alike.
/// `on_run` is told each finished run (for progress).
BenchResults run_bench(const BenchWorkload& workload, const BenchPlan& plan,
                       const std::function<void(const BenchRow&)>& on_run = {});

/// The check behind `identical`: same structure and bitwise-equal log-odds.
bool same_map(const Octree& ours, const Octree& reference);

/// kExitDiffers when any octoray map differs from OctoMap's, else kExitOk.
int bench_exit_code(const BenchResults& results);

/// Whether libgomp is loaded in this process (liboctomap built with OpenMP pulls it in).
bool openmp_runtime_loaded();

}  // namespace octoray::cli
