// SPDX-License-Identifier: BSD-3-Clause
#include "bench_report.hpp"

#include <charconv>
#include <cstdio>
#include <ostream>
#include <string>

namespace octoray::cli {

namespace {

double per_second(uint64_t count, double seconds) { return seconds > 0.0 ? static_cast<double>(count) / seconds : 0.0; }

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string stage_cell(double seconds) { return seconds < 0.0 ? "-" : format("%.3f", seconds); }

std::string identical_cell(const BenchRow& row) {
  if (row.engine == "octomap") return "reference";
  return row.identical ? "yes" : "NO";
}

/// Shortest round-trip text of a double, independent of the locale.
std::string json_number(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

std::string json_string(const std::string& value) {
  std::string quoted = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;  // no control characters in names
    quoted += c;
  }
  return quoted + "\"";
}

void print_notes(std::ostream& out, const BenchResults& results) {
  out << "octoray bench: " << results.scans << " scans, " << results.points << " points from";
  for (const std::string& input : results.inputs) out << " " << input;
  out << "\n  max range " << (results.plan.max_range_m < 0 ? std::string("unlimited")
                                                            : format("%g m", results.plan.max_range_m))
      << "; times are medians of " << results.plan.repeats << " run(s) each (wall clock; cpu = process CPU time)\n";
  out << "  machine: " << results.cpu_model << ", " << results.hardware_threads << " hardware threads, load average "
      << format("%.2f", results.load_before) << " before, " << format("%.2f", results.load_after) << " after\n";
  if (results.octomap_openmp)
    out << "  OctoMap: liboctomap runs with OpenMP here; its row uses all cores\n";
  else
    out << "  OctoMap: insertPointCloud, serial only: this liboctomap is built without OpenMP (no libgomp\n"
           "  loaded), so there is no OpenMP row\n";
  out << "  rates count the workload (points, rays, unique voxel updates) over the row's wall time\n";
}

}  // namespace

void print_bench_table(std::ostream& out, const BenchResults& results) {
  print_notes(out, results);
  char line[320];
  std::snprintf(line, sizeof line, "\n%-6s %-8s %-7s %3s %8s %8s %9s %8s %9s %7s %9s %8s %8s %8s %9s\n", "res_m",
                "engine", "backend", "thr", "wall_s", "cpu_s", "Mpoints/s", "Mrays/s", "Mupdate/s", "speedup",
                "traverse", "merge_s", "map_MB", "heap_MB", "identical");
  out << line;
  for (const BenchRow& row : results.rows) {
    std::snprintf(line, sizeof line, "%-6.3f %-8s %-7s %3d %8.3f %8.3f %9.3f %8.3f %9.3f %6.2fx %9s %8s %8.1f %8.1f %9s\n",
                  row.resolution_m, row.engine.c_str(), row.backend.c_str(), row.threads, row.wall_s, row.cpu_s,
                  per_second(row.points, row.wall_s) / 1e6, per_second(row.rays, row.wall_s) / 1e6,
                  per_second(row.voxel_updates, row.wall_s) / 1e6, row.speedup, stage_cell(row.traverse_s).c_str(),
                  stage_cell(row.merge_s).c_str(), static_cast<double>(row.map_bytes) / 1e6,
                  static_cast<double>(row.heap_bytes) / 1e6, identical_cell(row).c_str());
    out << line;
  }
  for (const BenchRow& row : results.rows)
    if (!row.identical)
      out << "FAIL: octoray " << row.backend << " with " << row.threads << " threads at " << row.resolution_m
          << " m built a map that differs from OctoMap's\n";
}

void write_bench_json(std::ostream& out, const BenchResults& results) {
  out << "{\n  \"tool\": \"octoray bench\",\n  \"inputs\": [";
  for (std::size_t i = 0; i < results.inputs.size(); ++i) out << (i ? ", " : "") << json_string(results.inputs[i]);
  out << "],\n  \"scans\": " << results.scans << ",\n  \"points\": " << results.points
      << ",\n  \"max_range_m\": " << json_number(results.plan.max_range_m) << ",\n  \"repeats\": " << results.plan.repeats
      << ",\n  \"octomap_openmp\": " << (results.octomap_openmp ? "true" : "false")
      << ",\n  \"machine\": {\"cpu_model\": " << json_string(results.cpu_model)
      << ", \"hardware_threads\": " << results.hardware_threads
      << ", \"load_before\": " << json_number(results.load_before)
      << ", \"load_after\": " << json_number(results.load_after) << "},\n  \"rows\": [\n";
  for (std::size_t i = 0; i < results.rows.size(); ++i) {
    const BenchRow& row = results.rows[i];
    auto stage = [](double seconds) { return seconds < 0.0 ? std::string("null") : json_number(seconds); };
    out << "    {\"engine\": " << json_string(row.engine) << ", \"backend\": " << json_string(row.backend)
        << ", \"threads\": " << row.threads << ", \"resolution_m\": " << json_number(row.resolution_m)
        << ", \"wall_s\": " << json_number(row.wall_s) << ", \"cpu_s\": " << json_number(row.cpu_s)
        << ", \"wall_samples_s\": [";
    for (std::size_t s = 0; s < row.wall_samples_s.size(); ++s)
      out << (s ? ", " : "") << json_number(row.wall_samples_s[s]);
    out << "], \"traverse_s\": " << stage(row.traverse_s) << ", \"merge_s\": " << stage(row.merge_s)
        << ", \"points\": " << row.points << ", \"rays\": " << row.rays << ", \"ray_steps\": " << row.ray_steps
        << ", \"voxel_updates\": " << row.voxel_updates
        << ", \"points_per_s\": " << json_number(per_second(row.points, row.wall_s))
        << ", \"rays_per_s\": " << json_number(per_second(row.rays, row.wall_s))
        << ", \"voxel_updates_per_s\": " << json_number(per_second(row.voxel_updates, row.wall_s))
        << ", \"speedup_vs_octomap\": " << json_number(row.speedup) << ", \"nodes\": " << row.nodes
        << ", \"map_bytes\": " << row.map_bytes << ", \"heap_bytes\": " << row.heap_bytes
        << ", \"identical\": " << (row.identical ? "true" : "false") << "}"
        << (i + 1 < results.rows.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
}

}  // namespace octoray::cli
