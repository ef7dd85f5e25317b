// SPDX-License-Identifier: BSD-3-Clause
// `octoray bench`: OctoMap and every octoray backend on the same scans in one process. A map
// that differs from OctoMap's fails the run (exit 1), so no speed is shown for a wrong map.
#include "bench_report.hpp"
#include "bench_runner.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"

#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <cstdio>
#include <iostream>

namespace octoray::cli {

namespace {

struct BenchArgs {
  std::vector<std::filesystem::path> inputs;
  std::vector<double> resolutions_m{0.1};
  double max_range_m = -1.0;
  std::vector<std::string> backends;  // empty: every available one
  std::vector<int> threads{0};
  int repeats = 3;
  std::filesystem::path json;
};

std::vector<Backend> chosen_backends(const std::vector<std::string>& names) {
  std::vector<Backend> backends;
  if (names.empty()) {
    for (Backend b : all_backends())
      if (backend_available(b)) backends.push_back(b);
    return backends;
  }
  for (const std::string& name : names) {
    const Backend backend = resolve_backend(*parse_backend(name));  // CLI11 checked the name
    if (!backend_available(backend))
      throw std::invalid_argument("backend '" + name + "' is not available in this build or on this machine");
    backends.push_back(backend);
  }
  return backends;
}

BenchWorkload load_workload(const std::vector<std::filesystem::path>& inputs) {
  std::vector<std::string> names;
  std::vector<Scan> scans;
  for (const auto& input : inputs) {
    names.push_back(input.string());
    const auto source = open_scan_source(input);
    while (auto scan = source->next()) scans.push_back(std::move(*scan));
  }
  return make_workload(std::move(names), std::move(scans));
}

void print_run(const BenchRow& run) {
  std::fprintf(stderr, "  %.3f m %s %s x%d: %.3f s\n", run.resolution_m, run.engine.c_str(), run.backend.c_str(),
               run.threads, run.wall_s);
}

int run_bench_command(const BenchArgs& args) {
  BenchPlan plan;
  plan.resolutions_m = args.resolutions_m;
  plan.max_range_m = args.max_range_m;
  plan.backends = chosen_backends(args.backends);
  plan.thread_counts = args.threads;
  plan.repeats = args.repeats;

  // Checked before the runs so a bad path fails at once, not after minutes of measuring.
  if (!args.json.empty()) check_output(args.json, {".json"}, args.inputs);
  const BenchWorkload workload = load_workload(args.inputs);
  const BenchResults results = run_bench(workload, plan, print_run);
  print_bench_table(std::cout, results);
  if (!args.json.empty()) detail::write_atomically(args.json, [&](std::ostream& out) { write_bench_json(out, results); });
  return bench_exit_code(results);
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Time OctoMap and octoray's backends on the same scans; exit 1 when a map differs from OctoMap's");
  bench->add_option("inputs", args->inputs, "Scan files: .graph, KITTI .bin, .ply, .xyz")->required();
  bench->add_option("--resolution", args->resolutions_m, "Voxel edges in metres, one run each")
      ->check(positive_number())
      ->capture_default_str();
  bench->add_option("--max-range", args->max_range_m, "Cut rays at this range in metres; negative: unlimited")
      ->check(finite_number())
      ->capture_default_str();
  bench->add_option("--backends", args->backends, "octoray backends, comma separated (default: all available)")
      ->delimiter(',')
      ->check(CLI::IsMember(backend_choices()));
  bench->add_option("--threads", args->threads, "Thread counts of the parallel backends; 0: all cores")
      ->delimiter(',')
      ->check(at_least(0))
      ->capture_default_str();
  bench->add_option("--repeat", args->repeats, "Runs of each configuration; the table shows medians")
      ->check(at_least(1))
      ->capture_default_str();
  bench->add_option("--json", args->json, "Also write the results (with every sample) as JSON (.json)");
  bench->callback([args, &exit_code] { exit_code = run_command([&] { return run_bench_command(*args); }); });
}

}  // namespace octoray::cli
