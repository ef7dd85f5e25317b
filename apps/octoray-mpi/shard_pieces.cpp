// SPDX-License-Identifier: BSD-3-Clause
// The per-piece halves of what src/io/binary_tree_body.cpp does for a whole tree: count the
// collapses writeBinary's max-likelihood prune would make without its stop, then, with the
// stop depth agreed over all ranks, the .bt shape and records below it.
#include "shard_pieces.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>

namespace octoray::mpi {

namespace {

/// A node as the max-likelihood, pruned tree has it.
struct Shape {
  bool leaf = false;
  float value = 0.0f;  ///< max-likelihood log-odds, for a leaf
};

float max_likelihood(const Octree& tree, float log_odds) {
  return tree.is_occupied(log_odds) ? tree.params().clamp_max : tree.params().clamp_min;
}

/// OctoMap's isNodeCollapsible on child shapes (absent children: not collapsible).
bool collapsible(const std::array<std::optional<Shape>, 8>& children) {
  for (const auto& child : children)
    if (!child || !child->leaf || child->value != children[0]->value) return false;
  return true;
}

/// Also counts the subtree's nodes into `nodes`.
Shape unstopped_shape(const Octree& tree, NodeRef ref, int depth, CollapseCounts& collapses, uint64_t& nodes) {
  nodes += 1;
  if (!tree.has_children(ref)) return {true, max_likelihood(tree, tree.log_odds(ref))};
  std::array<std::optional<Shape>, 8> children;
  for (int i = 0; i < 8; ++i)
    if (tree.child_exists(ref, i))
      children[i] = unstopped_shape(tree, tree.child(ref, i), depth + 1, collapses, nodes);
  if (depth == 0 || !collapsible(children)) return {};
  ++collapses[depth];
  return {true, children[0]->value};
}

/// Appends the .bt records of the node's subtree to `bytes` as writeBinary's prune, stopped
/// at `stop_depth`, leaves it (a node that collapses takes its records back); adds its
/// nodes in the .bt to `nodes`. One walk: the parent's record waits for its children.
Shape binary_records(const Octree& tree, NodeRef ref, int depth, int stop_depth, std::vector<char>& bytes,
                     uint64_t& nodes) {
  if (!tree.has_children(ref)) {
    nodes += 1;
    return {true, max_likelihood(tree, tree.log_odds(ref))};
  }
  const std::size_t at = bytes.size();
  bytes.resize(at + 2);
  uint64_t below = 0;
  std::array<std::optional<Shape>, 8> children;
  uint8_t bits[2] = {0, 0};
  // 2 bits a child, children 0-3 then 4-7: free leaf 01, occupied leaf 10, inner 11.
  for (int i = 0; i < 8; ++i) {
    if (!tree.child_exists(ref, i)) continue;
    children[i] = binary_records(tree, tree.child(ref, i), depth + 1, stop_depth, bytes, below);
    const unsigned code = !children[i]->leaf ? 3u : (tree.is_occupied(children[i]->value) ? 2u : 1u);
    bits[i / 4] |= static_cast<uint8_t>(code << (2 * (i % 4)));
  }
  if (depth > stop_depth && collapsible(children)) {
    bytes.resize(at);  // a leaf now: its records and its children's go
    nodes += 1;
    return {true, children[0]->value};
  }
  bytes[at] = static_cast<char>(bits[0]);
  bytes[at + 1] = static_cast<char>(bits[1]);
  nodes += 1 + below;
  return {};
}

void find(const Octree& tree, NodeRef ref, int depth, uint64_t prefix, int shard_depth, int owner,
          CollapseCounts& collapses, std::vector<LocalPiece>& pieces) {
  if (depth < shard_depth && tree.has_children(ref)) {
    for (int i = 0; i < 8; ++i)
      if (tree.child_exists(ref, i))
        find(tree, tree.child(ref, i), depth + 1, (prefix << 3) | static_cast<uint64_t>(i), shard_depth, owner,
             collapses, pieces);
    return;
  }
  Piece piece;
  piece.prefix = prefix;
  piece.depth = depth;
  piece.owner = owner;
  piece.log_odds = tree.log_odds(ref);
  piece.leaf = !tree.has_children(ref);
  const Shape shape = unstopped_shape(tree, ref, depth, collapses, piece.nodes);
  piece.ml_leaf = shape.leaf;
  piece.ml_value = shape.value;
  pieces.push_back(LocalPiece{piece, ref});
}

void write_ot_nodes(const Octree& tree, NodeRef ref, BlockWriter& out) {
  char record[5];
  const float value = tree.log_odds(ref);
  std::memcpy(record, &value, sizeof(float));
  uint8_t mask = 0;
  for (int i = 0; i < 8; ++i)
    if (tree.child_exists(ref, i)) mask |= static_cast<uint8_t>(1u << i);
  record[4] = static_cast<char>(mask);
  out.write(record);
  for (int i = 0; i < 8; ++i)
    if ((mask >> i) & 1) write_ot_nodes(tree, tree.child(ref, i), out);
}

}  // namespace

std::vector<LocalPiece> find_pieces(const Octree& tree, int shard_depth, int owner, CollapseCounts& collapses) {
  std::vector<LocalPiece> pieces;
  if (const auto root = tree.root()) find(tree, *root, 0, 0, shard_depth, owner, collapses, pieces);
  return pieces;
}

void describe_binary(const Octree& tree, int stop_depth, LocalPiece& local) {
  Piece& piece = local.piece;
  std::vector<char> bytes;
  piece.bt_nodes = 0;
  const Shape shape = binary_records(tree, local.node, piece.depth, stop_depth, bytes, piece.bt_nodes);
  piece.bt_leaf = shape.leaf;
  if (shape.leaf) piece.ml_value = shape.value;
  piece.bt_bytes = bytes.size();
}

void stream_ot(const Octree& tree, const LocalPiece& piece, BlockWriter& out) { write_ot_nodes(tree, piece.node, out); }

void stream_bt(const Octree& tree, int stop_depth, const LocalPiece& piece, BlockWriter& out) {
  std::vector<char> bytes;
  uint64_t nodes = 0;
  binary_records(tree, piece.node, piece.piece.depth, stop_depth, bytes, nodes);
  out.write(bytes);
}

void BlockWriter::write(std::span<const char> bytes) {
  while (!bytes.empty()) {
    const std::size_t take = std::min(bytes.size(), block_bytes_ - block_.size());
    block_.insert(block_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(take));
    bytes = bytes.subspan(take);
    if (block_.size() == block_bytes_) {
      sink_(block_);
      block_.clear();
    }
  }
}

void BlockWriter::finish() {
  if (!block_.empty()) sink_(block_);
  block_.clear();
}

}  // namespace octoray::mpi
