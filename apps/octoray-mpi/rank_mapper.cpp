// SPDX-License-Identifier: BSD-3-Clause
#include "rank_mapper.hpp"

#include "rank_agreement.hpp"

#include "core/backend_table.hpp"
#include "core/clock.hpp"

#include <algorithm>
#include <climits>
#include <iostream>
#include <map>
#include <span>
#include <string>

namespace octoray::mpi {

using detail::seconds_since;
using detail::VoxelUpdate;

namespace {

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("one scan's updates to one rank exceed MPI's count limit (" + std::to_string(n) + ")");
  return static_cast<int>(n);
}

/// The first round's counts of every rank, summed by shard, on every rank.
std::vector<ShardCount> gather_counts(MPI_Comm comm, int ranks, const std::vector<ShardCount>& mine) {
  static_assert(sizeof(ShardCount) == 2 * sizeof(uint64_t));
  int my_values = as_count(2 * mine.size());
  std::vector<int> values(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks), 0);
  check_mpi(MPI_Allgather(&my_values, 1, MPI_INT, values.data(), 1, MPI_INT, comm), "MPI_Allgather");
  for (int r = 1; r < ranks; ++r) offsets[r] = offsets[r - 1] + values[r - 1];
  std::vector<uint64_t> all(static_cast<std::size_t>(offsets.back() + values.back()));
  check_mpi(MPI_Allgatherv(mine.data(), my_values, MPI_UINT64_T, all.data(), values.data(), offsets.data(),
                           MPI_UINT64_T, comm),
            "MPI_Allgatherv");
  std::map<ShardId, uint64_t> summed;
  for (std::size_t i = 0; i + 1 < all.size(); i += 2) summed[all[i]] += all[i + 1];
  return {summed.begin(), summed.end()};
}

}  // namespace

RankMapper::RankMapper(const MapConfig& config, Backend backend, int threads, int device_index, int shard_depth,
                       MPI_Comm comm)
    : comm_(comm),
      parallel_merge_(detail::backend_entry(backend).parallel_merge),
      arena_(threads > 0 ? threads : tbb::task_arena::automatic),
      stage_(detail::make_update_stage(backend, detail::make_traversal_params(config.resolution_m, config.max_range_m),
                                       threads, device_index)),
      tree_(config.resolution_m, to_log_odds(config)),
      shards_(shard_depth, 1) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  shards_ = ShardTable(shard_depth, ranks_);
}

void RankMapper::resume(Octree tree, ShardTable shards, std::uint64_t scans_done) {
  tree_ = std::move(tree);
  shards_ = std::move(shards);
  balanced_ = true;
  scans_done_ = scans_done;
}

void RankMapper::map(ScanDealer& dealer, const std::function<void(std::uint64_t scans_done)>& after_round) {
  for (;;) {
    bool has_scan = false;
    all_or_none(comm_, [&] {
      std::optional<DealtScan> dealt = dealer.next();
      computed_.clear();
      if (!dealt) return;
      has_scan = true;
      const auto start = std::chrono::steady_clock::now();
      stage_->compute(dealt->scan, computed_);
      times_.traverse_s += seconds_since(start);
      stats_.scans += 1;
      stats_.points += dealt->scan.points_world.size();
      stats_ += computed_.counters;
      stats_.voxel_updates += computed_.updates.size();
      if (computed_.counters.dropped_rays > 0)
        std::cerr << "octoray: warning: rank " << rank_ << ": " << dealt->input.string() << ": scan "
                  << dealt->index_in_input << ": " << computed_.counters.dropped_rays << " of "
                  << computed_.counters.rays << " rays dropped, their origin or end outside the key range (see "
                  << "--origin-shift)" << std::endl;
    });
    int round_scans = has_scan ? 1 : 0;
    check_mpi(MPI_Allreduce(MPI_IN_PLACE, &round_scans, 1, MPI_INT, MPI_SUM, comm_), "MPI_Allreduce");
    if (round_scans == 0) return;
    if (!balanced_) shards_.balance(gather_counts(comm_, ranks_, count_by_shard(shards_, computed_.updates)));
    balanced_ = true;
    exchange_and_merge(computed_.updates);
    scans_done_ += static_cast<std::uint64_t>(round_scans);
    after_round(scans_done_);
  }
}

void RankMapper::exchange_and_merge(const std::vector<VoxelUpdate>& updates) {
  auto start = std::chrono::steady_clock::now();
  const auto n = static_cast<std::size_t>(ranks_);
  // The sorted updates fall in runs of one shard each: grouped by owner run by run, each
  // owner's part keeps the scan's order.
  struct Run {
    std::size_t begin, end;
    int owner;
  };
  std::vector<Run> runs;
  std::vector<int> send_counts(n, 0), send_offsets(n, 0), receive_counts(n, 0), receive_offsets(n, 0);
  for (std::size_t begin = 0; begin < updates.size();) {
    const ShardId shard = shards_.shard_of(updates[begin]);
    std::size_t end = begin + 1;
    while (end < updates.size() && shards_.shard_of(updates[end]) == shard) ++end;
    runs.push_back(Run{begin, end, shards_.owner(shard)});
    send_counts[static_cast<std::size_t>(runs.back().owner)] += static_cast<int>(end - begin);
    begin = end;
  }
  for (std::size_t r = 1; r < n; ++r) send_offsets[r] = send_offsets[r - 1] + send_counts[r - 1];
  sending_.resize(updates.size());  // keeps its capacity from round to round
  std::vector<int> fill = send_offsets;
  for (const Run& run : runs) {
    std::copy(updates.begin() + static_cast<std::ptrdiff_t>(run.begin),
              updates.begin() + static_cast<std::ptrdiff_t>(run.end),
              sending_.begin() + fill[static_cast<std::size_t>(run.owner)]);
    fill[static_cast<std::size_t>(run.owner)] += static_cast<int>(run.end - run.begin);
  }
  for (std::size_t r = 0; r < n; ++r)
    if (static_cast<int>(r) != rank_) traffic_.bytes_sent += sizeof(VoxelUpdate) * send_counts[r];

  // This rank's own part is merged from sending_, not copied through MPI.
  const auto self = static_cast<std::size_t>(rank_);
  const int own_count = send_counts[self];
  send_counts[self] = 0;
  check_mpi(MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
  std::size_t receiving_total = static_cast<std::size_t>(receive_counts[0]);
  for (std::size_t r = 1; r < n; ++r) {
    receive_offsets[r] = as_count(static_cast<std::size_t>(receive_offsets[r - 1]) + receive_counts[r - 1]);
    receiving_total += static_cast<std::size_t>(receive_counts[r]);
  }
  received_.resize(receiving_total);
  check_mpi(MPI_Alltoallv(sending_.data(), send_counts.data(), send_offsets.data(), MPI_UINT64_T, received_.data(),
                          receive_counts.data(), receive_offsets.data(), MPI_UINT64_T, comm_),
            "MPI_Alltoallv");
  times_.exchange_s += seconds_since(start);

  start = std::chrono::steady_clock::now();
  traffic_.updates_owned += received_.size() + static_cast<std::size_t>(own_count);
  all_or_none(comm_, [&] {
    // Rank r sent the round's r-th scan: merging in rank order is merging in scan order.
    arena_.execute([&] {
      for (std::size_t r = 0; r < n; ++r) {
        const std::span<const VoxelUpdate> part =
            r == self ? std::span<const VoxelUpdate>(sending_.data() + send_offsets[r],
                                                     static_cast<std::size_t>(own_count))
                      : std::span<const VoxelUpdate>(received_.data() + receive_offsets[r],
                                                     static_cast<std::size_t>(receive_counts[r]));
        detail::apply_updates(tree_, part, parallel_merge_);
      }
    });
  });
  times_.merge_s += seconds_since(start);
}

}  // namespace octoray::mpi
