// SPDX-License-Identifier: BSD-3-Clause
#include "update_exchange.hpp"

#include "rank_agreement.hpp"

#include "core/clock.hpp"

#include <algorithm>
#include <climits>
#include <limits>

namespace octoray::mpi {

using detail::seconds_since;
using detail::VoxelUpdate;

namespace {

/// Above every update: the bound of a batch that takes all that is left.
constexpr VoxelUpdate kNoBound = std::numeric_limits<VoxelUpdate>::max();

}  // namespace

UpdateExchange::UpdateExchange(MPI_Comm comm, std::size_t buffer_bytes) : comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  const auto n = static_cast<std::size_t>(ranks_);
  updates_per_sender_ = std::clamp<std::size_t>(buffer_bytes / sizeof(VoxelUpdate) / n, 1, INT_MAX);
  send_counts_.resize(n);
  send_offsets_.resize(n);
  receive_counts_.resize(n);
  receive_offsets_.resize(n);
}

void UpdateExchange::exchange(std::span<const VoxelUpdate> updates, const ShardTable& shards,
                              const std::function<void(OwnedParts)>& merge) {
  for (std::size_t begin = 0;;) {
    const auto start = std::chrono::steady_clock::now();
    // The batch ends before the key of this rank's first update past its share, or of the
    // rank whose share ends first: no rank sends more than its share. The hit bit is
    // cleared so that another rank's update of that key falls in the next batch too.
    VoxelUpdate bound = updates.size() - begin > updates_per_sender_
                            ? updates[begin + updates_per_sender_] & ~VoxelUpdate{1}
                            : kNoBound;
    check_mpi(MPI_Allreduce(MPI_IN_PLACE, &bound, 1, MPI_UINT64_T, MPI_MIN, comm_), "MPI_Allreduce");
    const std::size_t end =
        static_cast<std::size_t>(std::lower_bound(updates.begin() + static_cast<std::ptrdiff_t>(begin), updates.end(),
                                                  bound) -
                                 updates.begin());
    seconds_ += seconds_since(start);
    exchange_batch(updates.subspan(begin, end - begin), shards, merge);
    ++batches_;
    begin = end;
    if (bound == kNoBound) return;
  }
}

void UpdateExchange::exchange_batch(std::span<const VoxelUpdate> batch, const ShardTable& shards,
                                    const std::function<void(OwnedParts)>& merge) {
  const auto start = std::chrono::steady_clock::now();
  const auto n = static_cast<std::size_t>(ranks_);
  // The sorted updates fall in runs of one shard each: grouped by owner run by run, each
  // owner's part keeps the scan's order.
  struct Run {
    std::size_t begin, end;
    int owner;
  };
  std::vector<Run> runs;
  std::fill(send_counts_.begin(), send_counts_.end(), 0);
  for (std::size_t begin = 0; begin < batch.size();) {
    const ShardId shard = shards.shard_of(batch[begin]);
    std::size_t end = begin + 1;
    while (end < batch.size() && shards.shard_of(batch[end]) == shard) ++end;
    runs.push_back(Run{begin, end, shards.owner(shard)});
    send_counts_[static_cast<std::size_t>(runs.back().owner)] += static_cast<int>(end - begin);
    begin = end;
  }
  send_offsets_[0] = 0;
  for (std::size_t r = 1; r < n; ++r) send_offsets_[r] = send_offsets_[r - 1] + send_counts_[r - 1];
  const auto self = static_cast<std::size_t>(rank_);
  // A batch this rank owns whole (always on one rank) is merged where it is, not copied.
  const bool all_own = static_cast<std::size_t>(send_counts_[self]) == batch.size();
  if (!all_own) {
    sending_.resize(batch.size());  // keeps its capacity (one batch) from batch to batch
    std::vector<int> fill = send_offsets_;
    for (const Run& run : runs) {
      std::copy(batch.begin() + static_cast<std::ptrdiff_t>(run.begin),
                batch.begin() + static_cast<std::ptrdiff_t>(run.end),
                sending_.begin() + fill[static_cast<std::size_t>(run.owner)]);
      fill[static_cast<std::size_t>(run.owner)] += static_cast<int>(run.end - run.begin);
    }
  }
  for (std::size_t r = 0; r < n; ++r)
    if (static_cast<int>(r) != rank_) bytes_sent_ += sizeof(VoxelUpdate) * static_cast<std::size_t>(send_counts_[r]);

  // This rank's own part is merged from sending_ (or the batch), not copied through MPI.
  const int own_count = send_counts_[self];
  send_counts_[self] = 0;
  check_mpi(MPI_Alltoall(send_counts_.data(), 1, MPI_INT, receive_counts_.data(), 1, MPI_INT, comm_),
            "MPI_Alltoall");
  std::size_t receiving_total = static_cast<std::size_t>(receive_counts_[0]);
  receive_offsets_[0] = 0;
  for (std::size_t r = 1; r < n; ++r) {
    receive_offsets_[r] = mpi_count(static_cast<std::size_t>(receive_offsets_[r - 1]) + receive_counts_[r - 1],
                                     "one batch's received updates");
    receiving_total += static_cast<std::size_t>(receive_counts_[r]);
  }
  received_.resize(receiving_total);
  check_mpi(MPI_Alltoallv(sending_.data(), send_counts_.data(), send_offsets_.data(), MPI_UINT64_T, received_.data(),
                          receive_counts_.data(), receive_offsets_.data(), MPI_UINT64_T, comm_),
            "MPI_Alltoallv");
  std::vector<std::span<const VoxelUpdate>> parts(n);
  for (std::size_t r = 0; r < n; ++r)
    parts[r] = r == self ? (all_own ? batch
                                    : std::span<const VoxelUpdate>(sending_.data() + send_offsets_[r],
                                                                   static_cast<std::size_t>(own_count)))
                         : std::span<const VoxelUpdate>(received_.data() + receive_offsets_[r],
                                                        static_cast<std::size_t>(receive_counts_[r]));
  seconds_ += seconds_since(start);
  merge(parts);
}

}  // namespace octoray::mpi
