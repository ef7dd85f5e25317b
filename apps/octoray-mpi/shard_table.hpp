// SPDX-License-Identifier: BSD-3-Clause
// Which rank owns which part of the map. A shard is the subtree below one node at a fixed
// depth; its id is that node's Morton prefix (3 bits a level), so shards in id order are
// in the tree's pre-order and a sorted update list splits into contiguous runs of shards.
#pragma once

#include "core/octree_update.hpp"

#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace octoray::mpi {

using ShardId = uint64_t;

/// A shard and the updates it received (summed over the ranks that counted them).
using ShardCount = std::pair<ShardId, uint64_t>;

class ShardTable {
 public:
  ShardTable(int shard_depth, int ranks) : shard_depth_(shard_depth), ranks_(ranks) {}

  /// Deals the counted shards out, largest first, each to the rank with the fewest updates
  /// so far (ties: the lowest rank). Every rank gets the same table from the same counts.
  void balance(std::vector<ShardCount> counts);

  /// The balanced owners, to save with a checkpoint; assign() puts one back.
  const std::unordered_map<ShardId, int>& balanced() const { return owners_; }
  void assign(ShardId shard, int owner) { owners_[shard] = owner; }

  int shard_depth() const { return shard_depth_; }
  ShardId shard_of(detail::VoxelUpdate update) const { return (update >> 1) >> (3 * (kTreeDepth - shard_depth_)); }
  /// The balanced owner, or for a shard not counted in balance() the rank its id hashes to.
  int owner(ShardId shard) const;

 private:
  int shard_depth_;
  int ranks_;
  std::unordered_map<ShardId, int> owners_;
};

/// Updates per shard of one sorted update list, in shard order.
std::vector<ShardCount> count_by_shard(const ShardTable& table, std::span<const detail::VoxelUpdate> sorted);

}  // namespace octoray::mpi
