// SPDX-License-Identifier: BSD-3-Clause
#include "map_summary.hpp"

#include <iomanip>
#include <ostream>
#include <sys/resource.h>

namespace octoray::cli {

void summary_row(std::ostream& out, const char* name, uint64_t value) {
  out << "  " << std::left << std::setw(20) << name << std::right << std::setw(14) << value << "\n";
}

void summary_time_row(std::ostream& out, const char* name, double seconds, const char* note) {
  out << "  " << std::left << std::setw(20) << name << std::right << std::setw(14) << std::fixed
      << std::setprecision(3) << seconds << " s" << note << "\n";
}

void print_insert_counts(std::ostream& out, const InsertStats& stats) {
  summary_row(out, "scans", stats.scans);
  summary_row(out, "points", stats.points);
  summary_row(out, "non-finite skipped", stats.non_finite_points);
  summary_row(out, "rays", stats.rays);
  summary_row(out, "dropped rays", stats.dropped_rays);
  summary_row(out, "ray steps", stats.ray_steps);
  summary_row(out, "voxel updates", stats.voxel_updates);
}

namespace {
constexpr double kMiB = 1024.0 * 1024.0;

void memory_row(std::ostream& out, const char* name, std::size_t bytes) {
  // KiB for small maps, so they do not read as "0.0 MiB".
  const bool small = bytes < kMiB;
  out << "  " << std::left << std::setw(20) << name << std::right << std::setw(14) << std::fixed
      << std::setprecision(1) << bytes / (small ? 1024.0 : kMiB) << (small ? " KiB\n" : " MiB\n");
}
}  // namespace

std::size_t peak_memory_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

void print_map_summary(std::ostream& out, const Mapper& mapper, const MapTimes& times,
                       const std::filesystem::path& output) {
  const InsertStats& stats = mapper.stats();
  const Octree& tree = mapper.tree();
  out << "octoray map: " << output.string() << " (resolution " << tree.resolution_m() << " m, backend "
      << to_string(mapper.backend()) << ")\n";
  print_insert_counts(out, stats);
  summary_time_row(out, "time read", times.read_s, "  (waiting for the reader, which reads ahead)");
  summary_time_row(out, "time traverse", stats.traverse_s, "  (stages 1-2: rays, dedup)");
  summary_time_row(out, "time merge", stats.merge_s, "  (stage 3: octree update, prune)");
  summary_time_row(out, "time write", times.write_s);
  summary_time_row(out, "time total", times.total_s);
  if (stats.traverse_s + stats.merge_s > 0.0) {
    out << "  " << std::left << std::setw(20) << "insert rate" << std::right << std::setw(14) << std::fixed
        << std::setprecision(3) << stats.points / (stats.traverse_s + stats.merge_s) / 1e6 << " M points/s\n";
  }
  summary_row(out, "nodes", tree.node_count());
  summary_row(out, "leaves", tree.leaf_count());
  memory_row(out, "map memory", tree.memory_bytes());
  memory_row(out, "peak memory", peak_memory_bytes());
  out.unsetf(std::ios::floatfield);
}

}  // namespace octoray::cli
