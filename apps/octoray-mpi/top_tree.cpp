// SPDX-License-Identifier: BSD-3-Clause
#include "top_tree.hpp"

#include <cstring>
#include <limits>

namespace octoray::mpi {

TopTree::TopTree(std::vector<Piece> pieces, int shard_depth, const LogOddsParams& params)
    : pieces_(std::move(pieces)), shard_depth_(shard_depth), params_(params) {
  if (!pieces_.empty()) root_ = build(0, 0, 0, pieces_.size());
}

int TopTree::build(int depth, uint64_t prefix, std::size_t begin, std::size_t end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_[index].depth = depth;
  nodes_[index].children.fill(-1);
  if (end - begin == 1 && pieces_[begin].depth == depth) {
    const Piece& p = pieces_[begin];
    nodes_[index].piece = static_cast<int>(begin);
    nodes_[index].leaf = p.leaf;
    nodes_[index].log_odds = p.log_odds;
    return index;
  }
  const auto child_of = [&](const Piece& p) {
    return static_cast<int>((p.prefix >> (3 * (p.depth - depth - 1))) & 7);
  };
  std::array<int, 8> children;
  children.fill(-1);
  for (std::size_t b = begin; b < end;) {
    const int i = child_of(pieces_[b]);
    std::size_t e = b + 1;
    while (e < end && child_of(pieces_[e]) == i) ++e;
    children[i] = build(depth + 1, (prefix << 3) | static_cast<uint64_t>(i), b, e);
    b = e;
  }
  // As OctoMap prunes on the way up (pruneNode), else takes the max (getMaxChildLogOdds).
  bool collapsible = true;
  float max_value = -std::numeric_limits<float>::max();
  for (int i = 0; i < 8; ++i) {
    if (children[i] < 0) {
      collapsible = false;
      continue;
    }
    const Node& child = nodes_[children[i]];
    if (!child.leaf) collapsible = false;
    if (child.log_odds > max_value) max_value = child.log_odds;
  }
  for (int i = 1; i < 8 && collapsible; ++i)
    if (!(nodes_[children[i]].log_odds == nodes_[children[0]].log_odds)) collapsible = false;
  Node& node = nodes_[index];
  node.children = children;
  node.leaf = collapsible;
  node.log_odds = collapsible ? nodes_[children[0]].log_odds : max_value;
  return index;
}

TopTree::MlShape TopTree::unstopped(int index, CollapseCounts& collapses) const {
  const Node& node = nodes_[index];
  if (node.leaf) return {true, max_likelihood(node.log_odds)};
  if (node.piece >= 0) return {pieces_[node.piece].ml_leaf != 0, pieces_[node.piece].ml_value};
  std::array<MlShape, 8> shapes{};
  bool collapsible = true;
  for (int i = 0; i < 8; ++i) {
    if (node.children[i] < 0) {
      collapsible = false;
      continue;
    }
    shapes[i] = unstopped(node.children[i], collapses);
  }
  for (int i = 0; i < 8 && collapsible; ++i)
    if (!shapes[i].leaf || shapes[i].value != shapes[0].value) collapsible = false;
  if (node.depth == 0 || !collapsible) return {};
  ++collapses[node.depth];
  return {true, shapes[0].value};
}

void TopTree::count_collapses(CollapseCounts& collapses) const {
  if (root_ >= 0) unstopped(root_, collapses);
}

TopTree::MlShape TopTree::stopped(int index, int stop_depth) {
  Node& node = nodes_[index];
  MlShape shape;
  if (node.leaf) {
    shape = {true, max_likelihood(node.log_odds)};
  } else if (node.piece >= 0) {
    shape = {pieces_[node.piece].bt_leaf != 0, pieces_[node.piece].ml_value};
  } else {
    std::array<MlShape, 8> shapes{};
    bool collapsible = node.depth > stop_depth;
    for (int i = 0; i < 8; ++i) {
      if (node.children[i] < 0) {
        collapsible = false;
        continue;
      }
      shapes[i] = stopped(node.children[i], stop_depth);
    }
    for (int i = 0; i < 8 && collapsible; ++i)
      if (!shapes[i].leaf || shapes[i].value != shapes[0].value) collapsible = false;
    if (collapsible) shape = {true, shapes[0].value};
  }
  node.bt_leaf = shape.leaf;
  node.bt_value = shape.value;
  return shape;
}

void TopTree::describe_binary(int stop_depth) {
  if (root_ >= 0) stopped(root_, stop_depth);
}

uint64_t TopTree::count(int index, bool binary) const {
  const Node& node = nodes_[index];
  if (node.leaf || (binary && node.bt_leaf)) return 1;
  if (node.piece >= 0) return binary ? pieces_[node.piece].bt_nodes : pieces_[node.piece].nodes;
  uint64_t n = 1;
  for (const int child : node.children)
    if (child >= 0) n += count(child, binary);
  return n;
}

uint64_t TopTree::node_count(bool binary) const { return root_ < 0 ? 0 : count(root_, binary); }

void TopTree::emit_node(int index, bool binary, const ByteSink& top,
                        const std::function<void(const Piece&)>& piece) const {
  const Node& node = nodes_[index];
  if (binary) {
    if (node.leaf || node.bt_leaf) return;  // its code is in its parent's record
    if (node.piece >= 0) return piece(pieces_[node.piece]);
    uint8_t bits[2] = {0, 0};
    for (int i = 0; i < 8; ++i) {
      if (node.children[i] < 0) continue;
      const Node& child = nodes_[node.children[i]];
      const bool leaf = child.leaf || child.bt_leaf;
      const float value = child.leaf ? max_likelihood(child.log_odds) : child.bt_value;
      const unsigned code = !leaf ? 3u : (value >= params_.occupied ? 2u : 1u);
      bits[i / 4] |= static_cast<uint8_t>(code << (2 * (i % 4)));
    }
    const char record[2] = {static_cast<char>(bits[0]), static_cast<char>(bits[1])};
    top(record);
  } else {
    if (node.piece >= 0) return piece(pieces_[node.piece]);  // its own node first
    char record[5];
    std::memcpy(record, &node.log_odds, sizeof(float));
    uint8_t mask = 0;
    if (!node.leaf)  // a top leaf's pieces are hidden: it was pruned
      for (int i = 0; i < 8; ++i)
        if (node.children[i] >= 0) mask |= static_cast<uint8_t>(1u << i);
    record[4] = static_cast<char>(mask);
    top(record);
    if (node.leaf) return;
  }
  for (const int child : node.children)
    if (child >= 0) emit_node(child, binary, top, piece);
}

void TopTree::emit(bool binary, const ByteSink& top, const std::function<void(const Piece&)>& piece) const {
  if (root_ >= 0) emit_node(root_, binary, top, piece);
}

}  // namespace octoray::mpi
