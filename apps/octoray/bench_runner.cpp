// SPDX-License-Identifier: BSD-3-Clause
#include "bench_runner.hpp"

#include "commands.hpp"

#include <octoray/mapper.hpp>

#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <link.h>
#include <malloc.h>
#include <memory>
#include <thread>

namespace octoray::cli {

namespace {

struct Configuration {
  std::string engine;
  Backend backend = Backend::serial;
  int threads = 1;  ///< 0: all cores
};

/// What one run measured.
struct Sample {
  double wall_s = 0.0, cpu_s = 0.0;
  InsertStats stats;
  std::size_t nodes = 0, map_bytes = 0, heap_bytes = 0;
};

double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// malloc'd bytes in use: the arenas plus the large blocks malloc maps directly, where big
/// node pools and hash tables live.
std::size_t heap_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

/// Times `body` in wall-clock and process CPU time, and the heap it leaves allocated.
template <typename Body>
void measure(Sample& sample, const Body& body) {
  const std::size_t heap_before = heap_in_use();
  const double cpu_before = cpu_seconds();
  const auto wall_before = std::chrono::steady_clock::now();
  body();
  sample.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_before).count();
  sample.cpu_s = cpu_seconds() - cpu_before;
  const std::size_t heap_after = heap_in_use();
  sample.heap_bytes = heap_after > heap_before ? heap_after - heap_before : 0;
}

std::unique_ptr<octomap::OcTree> run_octomap(const BenchWorkload& workload, double resolution_m,
                                             double max_range_m, Sample& sample) {
  std::unique_ptr<octomap::OcTree> tree;
  measure(sample, [&] {
    tree = std::make_unique<octomap::OcTree>(resolution_m);
    for (std::size_t i = 0; i < workload.scans.size(); ++i) {
      const Eigen::Vector3f& o = workload.scans[i].origin_world;
      tree->insertPointCloud(workload.clouds[i], octomap::point3d(o.x(), o.y(), o.z()), max_range_m,
                             /*lazy_eval=*/false, /*discretize=*/false);
    }
  });
  sample.nodes = tree->size();
  sample.map_bytes = tree->memoryUsage();
  return tree;
}

bool run_octoray(const BenchWorkload& workload, const MapConfig& config, const Configuration& configuration,
                 const Octree& reference, const BenchPlan& plan, Sample& sample) {
  std::unique_ptr<Mapper> mapper;
  measure(sample, [&] {
    mapper = std::make_unique<Mapper>(config, MapperOptions{configuration.backend, configuration.threads});
    for (const Scan& scan : workload.scans) mapper->insert(scan);
  });
  sample.stats = mapper->stats();
  sample.nodes = mapper->tree().node_count();
  sample.map_bytes = mapper->tree().memory_bytes();
  if (plan.alter_map_for_test) plan.alter_map_for_test(mapper->tree());
  return same_map(mapper->tree(), reference);
}

double load_average_1min() {
  double load = 0.0;
  return getloadavg(&load, 1) == 1 ? load : -1.0;
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      return line.substr(line.find(':') + 2);
  return "unknown";
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<Configuration> configurations(const BenchPlan& plan) {
  std::vector<Configuration> result{{"octomap", Backend::serial, 1}};
  for (Backend backend : plan.backends) {
    if (backend == Backend::serial) {
      result.push_back({"octoray", backend, 1});
      continue;
    }
    for (int threads : plan.thread_counts) result.push_back({"octoray", backend, threads});
  }
  return result;
}

BenchRow summarize(const Configuration& configuration, double resolution_m, const std::vector<Sample>& samples) {
  BenchRow row;
  row.engine = configuration.engine;
  row.backend = std::string(to_string(configuration.backend));
  row.threads = configuration.threads > 0 ? configuration.threads : tbb::this_task_arena::max_concurrency();
  row.resolution_m = resolution_m;
  std::vector<double> cpu, traverse, merge;
  for (const Sample& s : samples) {
    row.wall_samples_s.push_back(s.wall_s);
    cpu.push_back(s.cpu_s);
    traverse.push_back(s.stats.traverse_s);
    merge.push_back(s.stats.merge_s);
  }
  row.wall_s = median(row.wall_samples_s);
  row.cpu_s = median(cpu);
  if (configuration.engine == "octoray") {
    row.traverse_s = median(traverse);
    row.merge_s = median(merge);
  }
  const Sample& last = samples.back();
  row.points = last.stats.points;
  row.rays = last.stats.rays;
  row.ray_steps = last.stats.ray_steps;
  row.voxel_updates = last.stats.voxel_updates;
  row.nodes = last.nodes;
  row.map_bytes = last.map_bytes;
  row.heap_bytes = last.heap_bytes;
  return row;
}

}  // namespace

BenchWorkload make_workload(std::vector<std::string> inputs, std::vector<Scan> scans) {
  BenchWorkload workload;
  workload.inputs = std::move(inputs);
  workload.clouds.resize(scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    workload.clouds[i].reserve(scans[i].points_world.size());
    for (const Eigen::Vector3f& p : scans[i].points_world) workload.clouds[i].push_back(p.x(), p.y(), p.z());
    workload.points += scans[i].points_world.size();
  }
  workload.scans = std::move(scans);
  return workload;
}

bool same_map(const Octree& ours, const Octree& reference) { return ours == reference; }

BenchResults run_bench(const BenchWorkload& workload, const BenchPlan& plan,
                       const std::function<void(const BenchRow&)>& on_run) {
  BenchResults results;
  results.plan = plan;
  results.inputs = workload.inputs;
  results.scans = workload.scans.size();
  results.points = workload.points;
  results.octomap_openmp = openmp_runtime_loaded();
  results.cpu_model = cpu_model();
  results.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  results.load_before = load_average_1min();
  const std::vector<Configuration> configs = configurations(plan);

  for (double resolution_m : plan.resolutions_m) {
    MapConfig config;
    config.resolution_m = resolution_m;
    config.max_range_m = plan.max_range_m;
    std::vector<std::vector<Sample>> samples(configs.size());
    std::vector<bool> identical(configs.size(), true);
    std::unique_ptr<Octree> reference;  // OctoMap's map of the first repeat
    for (int repeat = 0; repeat < plan.repeats; ++repeat) {
      for (std::size_t c = 0; c < configs.size(); ++c) {
        Sample sample;
        if (c == 0) {
          const auto tree = run_octomap(workload, resolution_m, plan.max_range_m, sample);
          if (!reference) reference = std::make_unique<Octree>(Octree::from_octomap(*tree));
        } else if (!run_octoray(workload, config, configs[c], *reference, plan, sample)) {
          identical[c] = false;
        }
        samples[c].push_back(sample);
        if (on_run) on_run(summarize(configs[c], resolution_m, {sample}));
      }
    }
    const std::size_t first_row = results.rows.size();
    for (std::size_t c = 0; c < configs.size(); ++c) {
      results.rows.push_back(summarize(configs[c], resolution_m, samples[c]));
      results.rows.back().identical = identical[c];
    }
    // OctoMap does not count its work; it is the same workload as octoray's first row.
    BenchRow& octomap_row = results.rows[first_row];
    if (configs.size() > 1) {
      const BenchRow& counted = results.rows[first_row + 1];
      octomap_row.points = counted.points;
      octomap_row.rays = counted.rays;
      octomap_row.ray_steps = counted.ray_steps;
      octomap_row.voxel_updates = counted.voxel_updates;
    }
    for (std::size_t r = first_row; r < results.rows.size(); ++r)
      results.rows[r].speedup = octomap_row.wall_s / results.rows[r].wall_s;
  }
  results.load_after = load_average_1min();
  return results;
}

int bench_exit_code(const BenchResults& results) {
  for (const BenchRow& row : results.rows)
    if (!row.identical) return kExitDiffers;
  return kExitOk;
}

bool openmp_runtime_loaded() {
  bool found = false;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        const char* name = info->dlpi_name ? info->dlpi_name : "";
        if (std::strstr(name, "libgomp") || std::strstr(name, "libomp")) *static_cast<bool*>(data) = true;
        return 0;
      },
      &found);
  return found;
}

}  // namespace octoray::cli
