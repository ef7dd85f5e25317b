// SPDX-License-Identifier: BSD-3-Clause
// --checkpoint-every and --resume over ranks. Each rank checkpoints its own tree with
// `octoray map`'s Checkpoints (a CRC-checked sidecar and an .ot), alternating between two
// sets, OUT.rank-R.even and OUT.rank-R.odd: writing checkpoint j never touches checkpoint
// j-1, so a job killed while some ranks have written j and others not still has j-1 on
// every rank. Rank 0 saves the balanced shard table once, as OUT.mpi-shards. A resumed job
// starts from the last checkpoint that every rank holds.
#pragma once

#include "shard_table.hpp"

#include "checkpoint.hpp"

#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace octoray::mpi {

class RankCheckpoints {
 public:
  /// `parameters`: map_parameters() of the run; the rank count and shard depth are added.
  RankCheckpoints(const std::filesystem::path& output, const std::string& parameters, int shard_depth,
                  MPI_Comm comm);

  /// Collective: every rank's tree after `scans_done` scans (a round's end).
  void write(const Octree& tree, const ShardTable& shards, std::uint64_t scans_done);

  struct Resumed {
    Octree tree;
    ShardTable shards;
    std::uint64_t scans_done = 0;
  };
  /// Collective: the last checkpoint every rank holds. Throws RankFailure when there is
  /// none, or when a file fails its checks or was made with other parameters.
  Resumed resume(double resolution_m, const LogOddsParams& params);

  /// Collective: removes every rank's checkpoint files and the shard table.
  void remove();

 private:
  std::filesystem::path set_path(int set) const;
  std::filesystem::path shards_path() const;

  std::filesystem::path output_;
  std::string parameters_;
  int shard_depth_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  cli::Checkpoints sets_[2];
  std::uint64_t written_ = 0;  ///< checkpoints written by this run
  bool shards_saved_ = false;
};

}  // namespace octoray::mpi
