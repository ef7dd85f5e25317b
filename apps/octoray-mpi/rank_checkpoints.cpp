// SPDX-License-Identifier: BSD-3-Clause
#include "rank_checkpoints.hpp"

#include "rank_agreement.hpp"

#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

namespace octoray::mpi {

namespace {

std::string with_layout(const std::string& parameters, int ranks, int shard_depth) {
  return parameters + "ranks " + std::to_string(ranks) + "\nshard_depth " + std::to_string(shard_depth) + "\n";
}

int comm_rank(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

int comm_size(MPI_Comm comm) {
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  return ranks;
}

std::filesystem::path rank_set(const std::filesystem::path& output, int rank, int set) {
  return output.string() + ".rank-" + std::to_string(rank) + (set == 0 ? ".even" : ".odd");
}

}  // namespace

RankCheckpoints::RankCheckpoints(const std::filesystem::path& output, const std::string& parameters, int shard_depth,
                                 MPI_Comm comm)
    : output_(output),
      parameters_(with_layout(parameters, comm_size(comm), shard_depth)),
      shard_depth_(shard_depth),
      comm_(comm),
      rank_(comm_rank(comm)),
      ranks_(comm_size(comm)),
      sets_{cli::Checkpoints(rank_set(output, rank_, 0), parameters_),
            cli::Checkpoints(rank_set(output, rank_, 1), parameters_)} {}

std::filesystem::path RankCheckpoints::shards_path() const { return output_.string() + ".mpi-shards"; }

void RankCheckpoints::write(const Octree& tree, const ShardTable& shards, std::uint64_t scans_done) {
  all_or_none(comm_, [&] {
    if (rank_ == 0 && !shards_saved_) {
      // The table never changes after the first round: saved once, before any checkpoint.
      detail::write_atomically(shards_path(), [&](std::ostream& out) {
        out << parameters_;
        for (const auto& [shard, owner] : shards.balanced()) out << "shard " << shard << " " << owner << "\n";
      });
    }
    shards_saved_ = true;
    sets_[written_ % 2].write(tree, scans_done);
    ++written_;
  });
}

RankCheckpoints::Resumed RankCheckpoints::resume(double resolution_m, const LogOddsParams& params) {
  std::optional<cli::Resumed> found[2];
  std::uint64_t mine[2] = {0, 0};  // 0: no checkpoint in that set (one holds at least a scan)
  std::optional<Resumed> resumed;
  all_or_none(comm_, [&] {
    for (int set = 0; set < 2; ++set) {
      if (!std::filesystem::exists(rank_set(output_, rank_, set).string() + ".checkpoint")) continue;
      found[set].emplace(sets_[set].resume(resolution_m, params));
      mine[set] = found[set]->scans_done;
    }
  });
  std::vector<std::uint64_t> all(2 * static_cast<std::size_t>(ranks_));
  check_mpi(MPI_Allgather(mine, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, comm_), "MPI_Allgather");
  all_or_none(comm_, [&] {
    std::uint64_t best = 0;
    for (const std::uint64_t candidate : {mine[0], mine[1]}) {
      bool everywhere = candidate > 0;
      for (int r = 0; r < ranks_ && everywhere; ++r)
        everywhere = all[2 * r] == candidate || all[2 * r + 1] == candidate;
      if (everywhere && candidate > best) best = candidate;
    }
    if (best == 0)
      throw IoError(output_.string() + ": no checkpoint that every rank holds (" +
                    rank_set(output_, rank_, 0).string() + ".checkpoint, " + rank_set(output_, rank_, 1).string() +
                    ".checkpoint)");
    std::ifstream in(shards_path());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw IoError(shards_path().string() + ": cannot read");
    if (text.rfind(parameters_, 0) != 0)
      throw IoError(shards_path().string() + ": made by a run with other parameters or ranks");
    ShardTable shards(shard_depth_, ranks_);
    std::istringstream lines(text.substr(parameters_.size()));
    std::string word;
    ShardId shard = 0;
    int owner = 0;
    while (lines >> word >> shard >> owner) {
      if (word != "shard" || owner < 0 || owner >= ranks_) throw IoError(shards_path().string() + ": bad shard line");
      shards.assign(shard, owner);
    }
    const int set = found[0] && found[0]->scans_done == best ? 0 : 1;
    written_ = static_cast<std::uint64_t>(set) + 1;  // the next checkpoint goes to the other set
    shards_saved_ = true;
    resumed.emplace(Resumed{std::move(found[set]->tree), std::move(shards), best});
  });
  return std::move(*resumed);
}

void RankCheckpoints::remove() {
  all_or_none(comm_, [&] {
    sets_[0].remove();
    sets_[1].remove();
    if (rank_ == 0) std::filesystem::remove(shards_path());
  });
}

}  // namespace octoray::mpi
