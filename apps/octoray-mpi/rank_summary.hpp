// SPDX-License-Identifier: BSD-3-Clause
// The report octoray-mpi's rank 0 prints: the totals `octoray map` prints, how many ranks
// ran, and each rank's times, traffic and memory.
#pragma once

#include "rank_mapper.hpp"

#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace octoray::mpi {

struct RankReport {
  InsertStats stats;
  RankTimes times;
  RankTraffic traffic;
  double read_s = 0.0;
  double write_s = 0.0;
  double total_s = 0.0;
  std::uint64_t map_bytes = 0;
  std::uint64_t peak_bytes = 0;
};

struct RunDescription {
  std::filesystem::path output;
  double resolution_m = 0.0;
  std::string backend;
  int shard_depth = 0;
  std::uint64_t node_count = 0;
};

/// Collective: gathers every rank's report on rank 0, which prints the summary to `out`.
void print_rank_summary(std::ostream& out, const RunDescription& run, const RankReport& mine, MPI_Comm comm);

}  // namespace octoray::mpi
