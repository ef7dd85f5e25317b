// SPDX-License-Identifier: BSD-3-Clause
#include "rank_mapper.hpp"

#include "rank_agreement.hpp"
#include "rank_status.hpp"

#include "core/backend_table.hpp"
#include "core/clock.hpp"

#include <iostream>
#include <map>

namespace octoray::mpi {

using detail::seconds_since;
using detail::VoxelUpdate;

namespace {

/// The first round's counts of every rank, summed by shard, on every rank.
std::vector<ShardCount> gather_counts(MPI_Comm comm, int ranks, const std::vector<ShardCount>& mine) {
  static_assert(sizeof(ShardCount) == 2 * sizeof(uint64_t));
  int my_values = mpi_count(2 * mine.size(), "the first round's shard counts");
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
                       std::size_t exchange_buffer_bytes, MPI_Comm comm)
    : comm_(comm),
      parallel_merge_(detail::backend_entry(backend).parallel_merge),
      arena_(threads > 0 ? threads : tbb::task_arena::automatic),
      stage_(detail::make_update_stage(backend, detail::make_traversal_params(config.resolution_m, config.max_range_m),
                                       threads, device_index)),
      tree_(config.resolution_m, to_log_odds(config)),
      shards_(shard_depth, 1),
      exchange_(comm, exchange_buffer_bytes) {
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
    std::string dealt_scan;  // "FILE scan K", for rank_status
    all_or_none(comm_, [&] {
      std::optional<DealtScan> dealt = dealer.next();
      computed_.clear();
      if (!dealt) return;
      has_scan = true;
      dealt_scan = dealt->input.string() + " scan " + std::to_string(dealt->index_in_input);
      rank_status::report("tracing " + dealt_scan);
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
    rank_status::report("exchanging the updates of " + (has_scan ? dealt_scan + ", " : std::string()) +
                        "the round of the log's scans " + std::to_string(scans_done_) + " to " +
                        std::to_string(scans_done_ + static_cast<std::uint64_t>(round_scans) - 1));
    if (!balanced_) shards_.balance(gather_counts(comm_, ranks_, count_by_shard(shards_, computed_.updates)));
    balanced_ = true;
    exchange_and_merge(computed_.updates);
    scans_done_ += static_cast<std::uint64_t>(round_scans);
    after_round(scans_done_);
  }
}

void RankMapper::exchange_and_merge(std::span<const VoxelUpdate> updates) {
  const double exchange_before_s = exchange_.seconds();
  const std::uint64_t sent_before = exchange_.bytes_sent();
  exchange_.exchange(updates, shards_, [&](OwnedParts parts) {
    const auto start = std::chrono::steady_clock::now();
    for (const auto& part : parts) traffic_.updates_owned += part.size();
    all_or_none(comm_, [&] {
      // Rank r sent the round's r-th scan: merging in rank order is merging in scan order.
      arena_.execute([&] {
        for (const auto& part : parts) detail::apply_updates(tree_, part, parallel_merge_);
      });
    });
    times_.merge_s += seconds_since(start);
  });
  times_.exchange_s += exchange_.seconds() - exchange_before_s;
  traffic_.bytes_sent += exchange_.bytes_sent() - sent_before;
  traffic_.batches = exchange_.batches();
}

}  // namespace octoray::mpi
