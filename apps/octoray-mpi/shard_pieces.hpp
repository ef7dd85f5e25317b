// SPDX-License-Identifier: BSD-3-Clause
// A rank's tree cut at the shard depth into pieces, each described in a few bytes so that
// every rank can rebuild the nodes above them, and streamed in the bytes an .ot or .bt
// file holds for it. A piece is a node at the shard depth, or a leaf above it (a pruned
// node covering shards all owned by this rank).
#pragma once

#include <octoray/octree.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace octoray::mpi {

/// Collapses per depth that writeBinary's prune would make without its early stop.
using CollapseCounts = std::array<uint64_t, kTreeDepth + 1>;

/// What the other ranks learn of a piece (sent as bytes: all ranks run one build).
struct Piece {
  uint64_t prefix = 0;  ///< Morton prefix of its node, 3 bits a level
  int32_t depth = 0;
  int32_t owner = 0;
  float log_odds = 0.0f;
  float ml_value = 0.0f;  ///< max-likelihood value, when ml_leaf or bt_leaf
  uint8_t leaf = 0;       ///< no children
  uint8_t ml_leaf = 0;    ///< a leaf after max-likelihood and a prune without stop
  uint8_t bt_leaf = 0;    ///< a leaf in the .bt (prune stopped at the stop depth)
  uint8_t padding = 0;
  uint64_t nodes = 0;     ///< of its subtree, itself included
  uint64_t bt_nodes = 0;  ///< of its subtree in the .bt
  uint64_t bt_bytes = 0;  ///< of its subtree's .bt records

  /// Its prefix at the shard depth: pieces in this order are in pre-order.
  uint64_t aligned_prefix(int shard_depth) const { return prefix << (3 * (shard_depth - depth)); }
};

struct LocalPiece {
  Piece piece;
  NodeRef node;
};

/// The pieces of `tree` in pre-order, described up to writeBinary's stop (unknown yet);
/// adds their collapses to `collapses`.
std::vector<LocalPiece> find_pieces(const Octree& tree, int shard_depth, int owner, CollapseCounts& collapses);

/// Fills bt_leaf, ml_value, bt_nodes and bt_bytes once the depth where prune() stops is known.
void describe_binary(const Octree& tree, int stop_depth, LocalPiece& piece);

using ByteSink = std::function<void(std::span<const char>)>;

/// Collects bytes into blocks of `block_bytes` for `sink` (one message or one file write
/// each, not one per node); finish() sends the rest.
class BlockWriter {
 public:
  BlockWriter(std::size_t block_bytes, ByteSink sink) : block_bytes_(block_bytes), sink_(std::move(sink)) {
    block_.reserve(block_bytes);
  }
  void write(std::span<const char> bytes);
  void finish();

 private:
  std::size_t block_bytes_;
  ByteSink sink_;
  std::vector<char> block_;
};

/// The piece's subtree as .ot nodes (float log-odds, child mask), in pre-order.
void stream_ot(const Octree& tree, const LocalPiece& piece, BlockWriter& out);
/// The piece's subtree as .bt records (2 bytes an inner node), in pre-order; holds one
/// piece's records at a time (a node's record is known only after its children's).
void stream_bt(const Octree& tree, int stop_depth, const LocalPiece& piece, BlockWriter& out);

}  // namespace octoray::mpi
