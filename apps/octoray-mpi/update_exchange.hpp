// SPDX-License-Identifier: BSD-3-Clause
// One round's exchange of updates, in batches of bounded size: every rank's scan of the
// round is cut at the same keys into ranges, and one range at a time goes to the owners.
// The ranges are disjoint in key, so each voxel still gets every update of the round in
// one batch, in scan order, and the tree is the one a single exchange would build
// (docs/distributed.md, "Why the file is the single-process file"); a rank's buffers hold
// one batch, whatever the length of a scan.
#pragma once

#include "shard_table.hpp"

#include "core/octree_update.hpp"

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace octoray::mpi {

/// The parts of one batch a rank owns, one a rank in rank order: the round's scans in order.
using OwnedParts = std::span<const std::span<const detail::VoxelUpdate>>;

class UpdateExchange {
 public:
  /// `buffer_bytes`: what a rank's send and receive buffers may hold together in one batch.
  UpdateExchange(MPI_Comm comm, std::size_t buffer_bytes);

  /// Collective: sends this rank's sorted `updates` to the owners of their shards and calls
  /// `merge` once a batch with what this rank owns of it (its own part not sent).
  void exchange(std::span<const detail::VoxelUpdate> updates, const ShardTable& shards,
                const std::function<void(OwnedParts)>& merge);

  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t batches() const { return batches_; }
  double seconds() const { return seconds_; }  ///< in MPI and grouping, not in `merge`

 private:
  void exchange_batch(std::span<const detail::VoxelUpdate> batch, const ShardTable& shards,
                      const std::function<void(OwnedParts)>& merge);

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  /// A rank sends at most this many updates a batch, so it receives at most ranks - 1 times
  /// as many: the buffers stay within buffer_bytes.
  std::size_t updates_per_sender_;
  std::vector<detail::VoxelUpdate> sending_, received_;  ///< one batch, grouped by owner
  std::vector<int> send_counts_, send_offsets_, receive_counts_, receive_offsets_;
  std::uint64_t bytes_sent_ = 0;
  std::uint64_t batches_ = 0;
  double seconds_ = 0.0;
};

}  // namespace octoray::mpi
