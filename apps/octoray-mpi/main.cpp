// SPDX-License-Identifier: BSD-3-Clause
// octoray-mpi: `octoray map` on N MPI ranks, the same file (docs/distributed.md). Every
// failure ends every rank: agreed failures through all_or_none, the rest by MPI_Abort.
#include "distributed_file.hpp"
#include "job_launcher.hpp"
#include "rank_agreement.hpp"
#include "rank_checkpoints.hpp"
#include "rank_mapper.hpp"
#include "rank_status.hpp"
#include "rank_summary.hpp"
#include "scan_dealer.hpp"

#include "cli_checks.hpp"
#include "commands.hpp"
#include "map_args.hpp"
#include "map_summary.hpp"

#include "core/clock.hpp"

#include <octoray/backend.hpp>

#include <mpi.h>

#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace octoray::mpi {

namespace {

using detail::seconds_since;

/// What octoray-mpi adds to `octoray map`'s arguments.
struct RankOptions {
  int shard_depth = 8;
  double exchange_buffer_mib = 16.0;
};

int run_mpi_map(const cli::MapArgs& args, const RankOptions& options, MPI_Comm comm) {
  const int shard_depth = options.shard_depth;
  const auto start = std::chrono::steady_clock::now();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  MapConfig config;
  Backend backend = Backend::automatic;
  std::optional<RankMapper> mapper;
  std::optional<RankCheckpoints> checkpoints;
  all_or_none(comm, [&] {
    if (args.mls.any())
      throw std::invalid_argument(std::string(!args.mls.path.empty()            ? "--mls"
                                              : !args.mls.extended_path.empty() ? "--extended"
                                                                                : "--elevation") +
                                  ": not distributed; use octoray map for surface maps");
    config = cli::check_before_mapping(args);
    const Backend requested = *parse_backend(args.backend);  // CLI11 checked the name
    backend = resolve_backend(requested);
    mapper.emplace(config, backend, args.threads, args.device_index, shard_depth,
                   static_cast<std::size_t>(options.exchange_buffer_mib * 1024 * 1024), comm);
    if (args.checkpoint_every > 0 || args.resume)
      checkpoints.emplace(args.output, cli::map_parameters(args, config), shard_depth, comm);
    if (rank == 0) rank_status::report_output(args.output);
    if (rank == 0 && requested == Backend::automatic) std::cout << explain_backend(requested) << "\n";
  });
  std::uint64_t scans_done = 0;
  if (args.resume) {
    RankCheckpoints::Resumed resumed = checkpoints->resume(config.resolution_m, to_log_odds(config));
    scans_done = resumed.scans_done;
    mapper->resume(std::move(resumed.tree), std::move(resumed.shards), scans_done);
    if (rank == 0) std::cout << "resuming after " << scans_done << " scans\n";
  }

  ScanDealer dealer(args, rank, ranks, scans_done);
  mapper->map(dealer, [&](std::uint64_t done) {
    // A checkpoint at the end of each round that reaches a multiple of --checkpoint-every.
    if (args.checkpoint_every > 0 && done / args.checkpoint_every > scans_done / args.checkpoint_every)
      checkpoints->write(mapper->tree(), mapper->shards(), done);
    scans_done = done;
  });

  const auto write_start = std::chrono::steady_clock::now();
  rank_status::report("writing " + args.output.string());
  const uint64_t node_count = write_distributed_tree(mapper->tree(), shard_depth, comm, args.output);
  rank_status::report("ending after writing " + args.output.string());
  RankReport report{mapper->stats(), mapper->times(), mapper->traffic(), dealer.read_s(), seconds_since(write_start),
                    seconds_since(start), mapper->tree().memory_bytes(), cli::peak_memory_bytes()};
  const RunDescription run{args.output, config.resolution_m, std::string(to_string(backend)), shard_depth, node_count};
  print_rank_summary(std::cout, run, report, comm);
  if (checkpoints) checkpoints->remove();
  return cli::kExitOk;
}

int run(int argc, char** argv, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  CLI::App app{"octoray-mpi: `octoray map` on MPI ranks, the same .ot/.bt (run under mpirun or srun)"};
  cli::MapArgs args;
  RankOptions options;
  cli::add_map_options(app, args);
  app.add_option("--shard-depth", options.shard_depth,
                 "Depth of the shards the map is split into (a shard has 2^(16-D) voxels a side); any depth gives "
                 "the same file")
      ->check(CLI::Range(1, kTreeDepth - 1))
      ->capture_default_str();
  app.add_option("--exchange-buffer-mib", options.exchange_buffer_mib,
                 "What a rank's buffers for sending and receiving updates hold at most: a round's updates go in "
                 "batches of this size (8 bytes an update); any size gives the same file")
      ->check(cli::positive_number())
      ->capture_default_str();
  app.add_option("--checkpoint-every", args.checkpoint_every,
                 "Each rank writes its part of the map (OUTPUT.rank-R.even/.odd.checkpoint) at the end of the round "
                 "that reaches every N scans")
      ->check(cli::at_least(1));
  app.add_flag("--resume", args.resume,
               "Continue a killed job from the last checkpoint every rank holds (same arguments, same rank count)");
  app.footer(
      "octoray-mpi --ranks N [--mpirun-arg ARG]... ARGS starts `mpirun ARG... -n N octoray-mpi ARGS` itself and, "
      "when a rank dies, names it and the file it was on and exits 2 (docs/distributed.md, \"Failures\").\n"
      "--mls of `octoray map` is not distributed (docs/distributed.md).");
  cli::add_help_footers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // Every rank parses the same arguments; one prints.
    if (error.get_exit_code() == 0) return rank == 0 ? app.exit(error) : cli::kExitOk;
    if (rank == 0) std::cerr << "octoray: " << error.what() << " (see octoray-mpi --help)" << std::endl;
    return cli::kExitBadInput;
  }
  try {
    return run_mpi_map(args, options, comm);
  } catch (const RankFailure& failure) {
    if (rank == 0) {
      std::cout.flush();
      std::cerr << "octoray: " << failure.what() << std::endl;
    }
    return cli::kExitBadInput;
  } catch (const std::exception& error) {
    // Only this rank knows: the others may wait in a collective call for it.
    std::cout.flush();
    std::cerr << "octoray: rank " << rank << ": " << error.what() << std::endl;
    MPI_Abort(comm, cli::kExitBadInput);
    return cli::kExitBadInput;
  }
}

}  // namespace

}  // namespace octoray::mpi

int main(int argc, char** argv) {
  try {
    // The launcher is no rank: it starts mpirun, before any MPI_Init.
    if (const auto request = octoray::mpi::launch_request(argc, argv)) return octoray::mpi::launch_ranks(*request);
  } catch (const std::exception& error) {
    std::cerr << "octoray: " << error.what() << std::endl;
    return octoray::cli::kExitBadInput;
  }
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  octoray::mpi::rank_status::start(rank);
  const int exit_code = octoray::mpi::run(argc, argv, MPI_COMM_WORLD);
  octoray::mpi::rank_status::end();
  MPI_Finalize();
  return exit_code;
}
