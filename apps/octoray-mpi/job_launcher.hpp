// SPDX-License-Identifier: BSD-3-Clause
// octoray-mpi --ranks N [--mpirun-arg ARG]... ARGS: runs `mpirun ARG... -n N octoray-mpi
// ARGS` and turns a rank's death, which Open MPI 4.1 reports only as mpirun's exit status
// 128 + the signal, into octoray's failure: one line naming the rank and the file and scan
// it was on (rank_status.hpp), no output file nor temporary left, exit 2. A job that ends
// by itself (0, or 2 on bad input) keeps its exit status; its output passes through.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace octoray::mpi {

struct LaunchRequest {
  int ranks = 0;
  std::vector<std::string> mpirun_args;  ///< put before mpirun's -n, as given
  std::vector<std::string> rank_args;    ///< every other argument, for each rank
};

/// The launch asked for by `argv`, or nothing when it holds neither --ranks nor
/// --mpirun-arg (a rank's command line). Throws std::invalid_argument on a bad --ranks,
/// a missing value, or --ranks under mpirun or srun.
std::optional<LaunchRequest> launch_request(int argc, char** argv);

/// Runs the job and waits for it: the exit status for octoray-mpi.
int launch_ranks(const LaunchRequest& request);

}  // namespace octoray::mpi
