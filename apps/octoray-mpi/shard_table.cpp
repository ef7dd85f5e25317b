// SPDX-License-Identifier: BSD-3-Clause
#include "shard_table.hpp"

#include <algorithm>

namespace octoray::mpi {

void ShardTable::balance(std::vector<ShardCount> counts) {
  std::sort(counts.begin(), counts.end(), [](const ShardCount& a, const ShardCount& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  std::vector<uint64_t> load(static_cast<std::size_t>(ranks_), 0);
  for (const auto& [shard, updates] : counts) {
    const auto least = std::min_element(load.begin(), load.end());
    *least += updates;
    owners_[shard] = static_cast<int>(least - load.begin());
  }
}

int ShardTable::owner(ShardId shard) const {
  if (const auto found = owners_.find(shard); found != owners_.end()) return found->second;
  // splitmix64's finalizer: neighbouring ids land on unrelated ranks.
  uint64_t h = shard + 0x9E3779B97F4A7C15ull;
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<int>(h % static_cast<uint64_t>(ranks_));
}

std::vector<ShardCount> count_by_shard(const ShardTable& table, std::span<const detail::VoxelUpdate> sorted) {
  std::vector<ShardCount> counts;
  for (const detail::VoxelUpdate update : sorted) {
    const ShardId shard = table.shard_of(update);
    if (counts.empty() || counts.back().first != shard) counts.emplace_back(shard, 0);
    ++counts.back().second;
  }
  return counts;
}

}  // namespace octoray::mpi
