// SPDX-License-Identifier: BSD-3-Clause
// The few nodes above the shard depth, rebuilt on every rank from every rank's pieces by
// the rule OctoMap's updates leave them in: a node exists when a child does, is a leaf when
// its 8 children are leaves of equal value, and otherwise holds the max of its children.
#pragma once

#include "shard_pieces.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace octoray::mpi {

class TopTree {
 public:
  /// `pieces`: every rank's, in pre-order (sorted by aligned_prefix), disjoint.
  TopTree(std::vector<Piece> pieces, int shard_depth, const LogOddsParams& params);

  const std::vector<Piece>& pieces() const { return pieces_; }
  std::vector<Piece>& pieces() { return pieces_; }

  /// Adds the collapses of the top nodes (max-likelihood prune without stop) to `collapses`.
  void count_collapses(CollapseCounts& collapses) const;
  /// Fixes the top nodes' .bt shapes once pieces() hold their bt_ fields.
  void describe_binary(int stop_depth);

  /// Nodes of the .ot (all log-odds) or of the .bt file.
  uint64_t node_count(bool binary) const;

  /// Pre-order emission of a file's data: `top` gets the top nodes' bytes, `piece` is called
  /// for each piece whose bytes come next (in order; a piece hidden below a top leaf, or a
  /// .bt leaf, has none and is skipped).
  void emit(bool binary, const ByteSink& top, const std::function<void(const Piece&)>& piece) const;

 private:
  struct Node {
    int depth = 0;
    int piece = -1;  ///< index into pieces_, when this node is a piece
    std::array<int, 8> children;  ///< indices into nodes_, -1: absent
    bool leaf = false;
    float log_odds = 0.0f;
    bool bt_leaf = false;
    float bt_value = 0.0f;
  };
  struct MlShape {
    bool leaf = false;
    float value = 0.0f;
  };

  int build(int depth, uint64_t prefix, std::size_t begin, std::size_t end);
  MlShape unstopped(int node, CollapseCounts& collapses) const;
  MlShape stopped(int node, int stop_depth);
  uint64_t count(int node, bool binary) const;
  void emit_node(int node, bool binary, const ByteSink& top, const std::function<void(const Piece&)>& piece) const;
  float max_likelihood(float log_odds) const {
    return log_odds >= params_.occupied ? params_.clamp_max : params_.clamp_min;
  }

  std::vector<Piece> pieces_;
  int shard_depth_;
  LogOddsParams params_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace octoray::mpi
