// SPDX-License-Identifier: BSD-3-Clause
// One rank's part of a distributed map: it traces its own scans (the library's stages 1-2)
// and merges into its tree (stage 3) the updates of every scan that fall in its shards,
// in scan order, so that each voxel sees the updates OctoMap's single tree would.
#pragma once

#include "scan_dealer.hpp"
#include "shard_table.hpp"
#include "update_exchange.hpp"

#include "core/update_stage.hpp"

#include <octoray/backend.hpp>
#include <octoray/config.hpp>
#include <octoray/octree.hpp>
#include <octoray/stats.hpp>

#include <mpi.h>
#include <tbb/task_arena.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace octoray::mpi {

struct RankTimes {
  double traverse_s = 0.0;  ///< stages 1-2 of this rank's scans
  double exchange_s = 0.0;  ///< MPI calls and grouping by owner, waiting for the slowest rank included
  double merge_s = 0.0;     ///< stage 3 of the updates this rank owns
};

struct RankTraffic {
  std::uint64_t bytes_sent = 0;  ///< update bytes sent to other ranks
  std::uint64_t updates_owned = 0;  ///< updates merged into this rank's tree
  std::uint64_t batches = 0;  ///< exchange batches, every rank the same count
};

class RankMapper {
 public:
  /// `backend`: resolved (not automatic). `exchange_buffer_bytes`: what the exchange's
  /// buffers hold at most (see UpdateExchange). Throws as the Mapper does for a backend that
  /// cannot run here.
  RankMapper(const MapConfig& config, Backend backend, int threads, int device_index, int shard_depth,
             std::size_t exchange_buffer_bytes, MPI_Comm comm);

  /// Goes on from a checkpoint: its tree holds the first `scans_done` scans' updates of this
  /// rank's shards, and `shards` is the table the checkpointed run balanced.
  void resume(Octree tree, ShardTable shards, std::uint64_t scans_done);

  /// Maps every scan of the log, a round of one scan a rank at a time, until no rank has a
  /// scan left; calls `after_round` (on every rank) with the scans done over all ranks. A
  /// failure on any rank ends every rank with RankFailure.
  void map(ScanDealer& dealer, const std::function<void(std::uint64_t scans_done)>& after_round);

  const Octree& tree() const { return tree_; }
  const ShardTable& shards() const { return shards_; }
  const InsertStats& stats() const { return stats_; }  ///< this rank's scans
  const RankTimes& times() const { return times_; }
  const RankTraffic& traffic() const { return traffic_; }

 private:
  /// Sends this rank's `updates` to their owners and merges what this rank owns, batch by
  /// batch, in each batch the lower (earlier) sender's scan first.
  void exchange_and_merge(std::span<const detail::VoxelUpdate> updates);

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  bool parallel_merge_;
  tbb::task_arena arena_;
  std::unique_ptr<detail::UpdateStage> stage_;
  detail::ScanUpdates computed_;
  Octree tree_;
  ShardTable shards_;
  UpdateExchange exchange_;
  bool balanced_ = false;  ///< the shard table is dealt (after the first round, or resumed)
  std::uint64_t scans_done_ = 0;  ///< over all ranks
  InsertStats stats_;
  RankTimes times_;
  RankTraffic traffic_;
};

}  // namespace octoray::mpi
