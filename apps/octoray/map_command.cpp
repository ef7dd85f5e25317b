// SPDX-License-Identifier: BSD-3-Clause
// `octoray map`: streams scans from each input into a Mapper and writes .ot or .bt.
// Parameters and their checks are graph2tree's, so the same arguments give the same file.
// Long runs: --checkpoint-every and --resume (checkpoint.hpp), Ctrl-C (stop_signal.hpp).
#include "checkpoint.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "map_args.hpp"
#include "map_summary.hpp"
#include "mls_output.hpp"
#include "more_outputs.hpp"
#include "progress.hpp"
#include "stop_signal.hpp"

#include "core/clock.hpp"

#include <octoray/io.hpp>
#include <octoray/mapper.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace octoray::cli {

namespace {

using detail::seconds_since;

/// One line a scan whose rays OctoMap would drop, as OctoMap drops them (it warns per point).
void warn_dropped_rays(const std::filesystem::path& input, std::size_t scan_index, std::uint64_t dropped,
                       std::uint64_t rays, double resolution_m) {
  std::cerr << "octoray: warning: " << input.string() << ": scan " << scan_index << ": " << dropped << " of " << rays
            << " rays dropped, their origin or end outside the key range (+-" << kTreeMaxVal * resolution_m
            << " m at this resolution; see --origin-shift)" << std::endl;
}

/// The Mapper of this run: a new one, or with --resume one that goes on from the last
/// checkpoint, which holds the first `scans_done` scans.
struct MapStart {
  std::unique_ptr<Mapper> mapper;
  std::uint64_t scans_done = 0;
};

MapStart start_mapper(const MapArgs& args, const MapConfig& config, std::optional<Checkpoints>& checkpoints) {
  const Backend requested = *parse_backend(args.backend);  // CLI11 checked the name
  const MapperOptions options{requested, args.threads, args.device_index};
  MapStart start;
  if (args.resume) {
    Resumed resumed = checkpoints->resume(config.resolution_m, to_log_odds(config));
    start.mapper = std::make_unique<Mapper>(config, std::move(resumed.tree), options);
    start.scans_done = resumed.scans_done;
  } else {
    start.mapper = std::make_unique<Mapper>(config, options);
  }
  if (requested == Backend::automatic) std::cout << explain_backend(requested) << "\n";
  if (args.resume)
    std::cout << "resuming after " << start.scans_done << " scans from " << checkpoints->sidecar().string() << "\n";
  return start;
}

/// Reads every input and inserts each scan the checkpoint does not hold yet, until the end
/// or a signal; returns the scans read, over all inputs (as checkpoints count them).
std::uint64_t insert_inputs(const MapArgs& args, const MapStart& start, MlsOutput& mls, MoreOutputs& more,
                            std::optional<Checkpoints>& checkpoints, StopOnSignal& stop, MapTimes& times) {
  Mapper& mapper = *start.mapper;
  const ScanSourceOptions options = source_options(args);
  ProgressBar progress;
  std::uint64_t scans_total = 0;
  for (std::size_t input = 0; input < args.inputs.size() && !stop.signal(); ++input) {
    auto read_start = std::chrono::steady_clock::now();
    const auto source = read_ahead(open_scan_source(args.inputs[input], options));
    const auto scans_in_input = source->size_hint();
    std::size_t scans_done = 0;
    while (!stop.signal()) {
      auto scan = source->next();
      if (!scan) break;
      times.read_s += seconds_since(read_start);
      ++scans_total;
      if (scans_total > start.scans_done) {  // else the checkpoint holds it already
        if (args.origin_shift) shift_scan(*scan, *args.origin_shift);
        const InsertStats before = mapper.stats();
        try {
          mapper.insert(*scan);
          mls.insert(*scan);
          more.insert(*scan);
        } catch (const std::bad_alloc&) {
          throw IoError(args.inputs[input].string() + ": scan " + std::to_string(scans_done) + ": out of memory while "
                        "mapping its " + std::to_string(scan->points_world.size()) + " points");
        }
        stop.save_on_signal();  // from now on a signal stops after this scan and saves the map
        if (const std::uint64_t dropped = mapper.stats().dropped_rays - before.dropped_rays; dropped > 0) {
          progress.finish();
          warn_dropped_rays(args.inputs[input], scans_done, dropped, mapper.stats().rays - before.rays,
                            mapper.config().resolution_m);
        }
        if (args.checkpoint_every > 0 && scans_total % args.checkpoint_every == 0)
          checkpoints->write(mapper.tree(), scans_total);
      }
      ++scans_done;
      // Each input counts alike; within one, scans count alike when their number is known.
      const double within = scans_in_input && *scans_in_input > 0
                                ? static_cast<double>(scans_done) / static_cast<double>(*scans_in_input)
                                : 0.0;
      progress.update((static_cast<double>(input) + std::min(within, 1.0)) / args.inputs.size(),
                      mapper.stats().points);
      read_start = std::chrono::steady_clock::now();
    }
    times.read_s += seconds_since(read_start);
  }
  progress.finish();
  return scans_total;
}

/// The key box of every scan's rays, for a --grid without --grid-bounds: a first pass
/// over the inputs (reading only; no ray is traced).
std::optional<KeyBox> scan_bounds(const MapArgs& args, const MapConfig& config) {
  KeyBoxBuilder bounds(config.resolution_m, config.max_range_m);
  const ScanSourceOptions options = source_options(args);
  for (const auto& input : args.inputs) {
    const auto source = open_scan_source(input, options);
    while (auto scan = source->next()) {
      if (args.origin_shift) shift_scan(*scan, *args.origin_shift);
      bounds.add(*scan);
    }
  }
  return bounds.box();
}

/// Beside the output, never over it: an interrupted run must not replace a complete map.
std::filesystem::path partial_path(const std::filesystem::path& output, std::uint64_t scans) {
  return output.parent_path() /
         (output.stem().string() + ".partial-" + std::to_string(scans) + output.extension().string());
}

/// Stopped by `signal` with `scans` in the tree (0: no scan mapped by this run): writes the
/// map so far beside the output (and a checkpoint when the run makes them), says where,
/// and returns 128 + signal.
int finish_stopped(const MapArgs& args, const Mapper& mapper, std::optional<Checkpoints>& checkpoints,
                   std::uint64_t scans, int signal) {
  std::cout.flush();
  std::cerr << "octoray: stopped by signal " << signal << " after " << scans << " scans; ";
  if (scans == 0) {
    std::cerr << "nothing was written" << std::endl;
    return 128 + signal;
  }
  const std::filesystem::path partial = partial_path(args.output, scans);
  write_tree(mapper.tree(), partial);
  if (checkpoints) checkpoints->write(mapper.tree(), scans);
  std::error_code ignored;
  std::cerr << "the map so far is in " << partial.string() << "; " << args.output.string()
            << (std::filesystem::exists(args.output, ignored) ? " was left as it was" : " was not written")
            << (!args.mls.any() && !args.more.any() ? "" : "; the other representations were not written")
            << (checkpoints ? "; continue with --resume" : "") << std::endl;
  return 128 + signal;
}

int run_map(const MapArgs& args) {
  const auto start_time = std::chrono::steady_clock::now();
  StopOnSignal stop;  // until the first scan is mapped, a signal ends the run at once
  const MapConfig config = check_before_mapping(args);
  MlsOutput mls(args.mls, config.max_range_m, args.threads);
  MoreOutputs more(args.more, config, args.more.grid_needs_scan_bounds() ? scan_bounds(args, config) : std::nullopt);
  std::optional<Checkpoints> checkpoints;
  if (args.checkpoint_every > 0 || args.resume) checkpoints.emplace(args.output, map_parameters(args, config));
  const MapStart start = start_mapper(args, config, checkpoints);
  Mapper& mapper = *start.mapper;
  more.attach_to(mapper);

  MapTimes times;
  const std::uint64_t scans_read = insert_inputs(args, start, mls, more, checkpoints, stop, times);
  // Stopped while skipping, the tree still holds the checkpoint's scans.
  const std::uint64_t scans_in_tree = std::max(scans_read, start.scans_done);
  if (const int signal = stop.signal())
    return finish_stopped(args, mapper, checkpoints, scans_read > start.scans_done ? scans_in_tree : 0, signal);
  if (scans_read < start.scans_done)
    throw IoError(checkpoints->sidecar().string() + ": the checkpoint holds " + std::to_string(start.scans_done) +
                  " scans but the inputs only " + std::to_string(scans_read));

  const auto write_start = std::chrono::steady_clock::now();
  write_tree(mapper.tree(), args.output);
  times.write_s = seconds_since(write_start);
  times.total_s = seconds_since(start_time);
  print_map_summary(std::cout, mapper, times, args.output);
  mls.write(std::cout);
  more.write(std::cout);
  if (checkpoints) checkpoints->remove();
  return kExitOk;
}

}  // namespace

void add_map_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* map = app.add_subcommand("map", "Map scans into an occupancy octree (.ot or .bt), as graph2tree would");
  add_map_options(*map, *args);
  add_more_output_options(*map, args->more);  // not distributed: octoray-mpi leaves them out
  map->add_option("--checkpoint-every", args->checkpoint_every,
                  "Write the map so far (OUTPUT.checkpoint with OUTPUT.checkpoint-a.ot or -b.ot) every N scans")
      ->check(at_least(1));
  map->add_flag("--resume", args->resume, "Continue a killed run from its last checkpoint (same arguments)");
  map->footer("Ctrl-C or SIGTERM before the first scan is mapped ends the run at once, writing nothing; after it, the "
              "run stops after the current scan and writes the map so far beside the output as "
              "STEM.partial-N.EXT (N scans), never over the output.");
  map->callback([args, &exit_code] { exit_code = run_command([&] { return run_map(*args); }); });
}

}  // namespace octoray::cli
