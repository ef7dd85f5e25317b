// SPDX-License-Identifier: BSD-3-Clause
// Private layout of octoray::Octree, shared by the files that implement it.
#pragma once

#include <octoray/octree.hpp>

#include "core/chunk_buffer.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace octoray::detail {

inline constexpr uint32_t kNoChildren = 0xFFFFFFFFu;
inline constexpr uint32_t kRootArena = 9;  ///< NodeRef::arena of the root node
inline constexpr uint32_t kTopArena = 8;   ///< holds the root's own child block

struct Node {
  float log_odds = 0.0f;
  uint32_t children = kNoChildren;  ///< block index in the child arena
};

/// OctoMap's isNodeCollapsible on a block of children: all 8 exist, are leaves and hold one
/// value (float ==, as OcTreeNode::operator== compares, so -0.0f equals 0.0f).
inline bool children_collapse(uint8_t mask, const Node* kids) {
  if (mask != 0xFF) return false;
  for (int i = 0; i < 8; ++i)
    if (kids[i].children != kNoChildren || !(kids[i].log_odds == kids[0].log_odds)) return false;
  return true;
}

/// OctoMap's getMaxChildLogOdds: the max over the existing children in their order
/// (std::max keeps the first of equal values).
inline float max_child_log_odds(uint8_t mask, const Node* kids) {
  float max_value = -std::numeric_limits<float>::max();
  for (int i = 0; i < 8; ++i)
    if ((mask >> i) & 1) max_value = std::max(max_value, kids[i].log_odds);
  return max_value;
}

/// Blocks of 8 sibling nodes with a mask of which siblings exist; freed blocks are reused.
/// Blocks live in chunks of a fixed size (one huge page) that never move once past a small
/// heap buffer: a chunk grows in place, and a small tree keeps a small chunk.
struct Arena {
  static constexpr uint32_t kChunkShift = 15;  ///< 32768 blocks = 2 MiB a chunk
  static constexpr uint32_t kChunkBlocks = 1u << kChunkShift;
  using Chunk = ChunkBuffer<Node>;
  static_assert(kChunkBlocks * 8 == Chunk::kMaxSize);

  std::vector<Chunk> chunks;
  std::vector<uint8_t> masks;
  std::vector<uint32_t> free_blocks;

  Node* block_nodes(uint32_t block) { return chunks[block >> kChunkShift].data() + (block & (kChunkBlocks - 1)) * 8; }
  const Node* block_nodes(uint32_t block) const {
    return chunks[block >> kChunkShift].data() + (block & (kChunkBlocks - 1)) * 8;
  }
  Node& node(uint32_t index) { return block_nodes(index >> 3)[index & 7]; }
  const Node& node(uint32_t index) const { return block_nodes(index >> 3)[index & 7]; }

  uint32_t allocate_block(uint8_t mask, float log_odds) {
    uint32_t block;
    if (!free_blocks.empty()) {
      block = free_blocks.back();
      free_blocks.pop_back();
    } else {
      block = static_cast<uint32_t>(masks.size());
      masks.push_back(0);
      if ((block >> kChunkShift) >= chunks.size()) {
        // A tree that fills one chunk is large: its later chunks are huge pages at once (at
        // Ouster 0.1 m serial, stage 3 took 0.381 s with 4 KiB pages faulted in one by one,
        // 0.243 s with huge pages).
        chunks.emplace_back();
        if (chunks.size() > 1) chunks.back().reserve(Chunk::kMaxSize);
      }
      Chunk& chunk = chunks.back();
      chunk.resize(chunk.size() + 8);
    }
    masks[block] = mask;
    Node* nodes = block_nodes(block);
    for (int i = 0; i < 8; ++i) nodes[i] = Node{log_odds, kNoChildren};
    return block;
  }
  void free_block(uint32_t block) {
    masks[block] = 0;
    free_blocks.push_back(block);
  }
  std::size_t memory_bytes() const {
    std::size_t bytes = chunks.capacity() * sizeof(Chunk) + masks.capacity() +
                        free_blocks.capacity() * sizeof(uint32_t);
    for (const auto& chunk : chunks) bytes += chunk.memory_bytes();
    return bytes;
  }
};

/// Index of the child of a depth-`depth` node that holds `key` (bit 0 x, bit 1 y, bit 2 z).
inline int child_index_at(const Key& key, int depth) {
  const int bit = kTreeDepth - 1 - depth;
  return ((key.x >> bit) & 1) | (((key.y >> bit) & 1) << 1) | (((key.z >> bit) & 1) << 2);
}

/// OctoMap's changed_keys with its insert/erase rule, keyed by Morton code.
struct ChangeTracker {
  bool enabled = false;
  std::unordered_map<uint64_t, bool> created_by_morton;

  /// One leaf update: `created` for a leaf made by it, else it flipped occupancy.
  void record(uint64_t morton, bool created) {
    if (created) {
      created_by_morton.try_emplace(morton, true);  // OctoMap's insert keeps an old entry
      return;
    }
    const auto it = created_by_morton.find(morton);
    if (it == created_by_morton.end()) {
      created_by_morton.emplace(morton, false);
    } else if (!it->second) {
      created_by_morton.erase(it);  // flipped back
    }
  }
};

/// An Octree's nodes: the root, and one arena per subtree of the root.
struct OctreeStorage {
  bool has_root = false;
  Node root;
  /// 0-7: the subtrees below each of the root's children; 8: the root's child block.
  Arena arenas[9];
  ChangeTracker changes;

  /// Arena that holds the children of `ref`.
  static uint32_t child_arena(NodeRef ref) {
    if (ref.arena == kRootArena) return kTopArena;
    if (ref.arena == kTopArena) return ref.index;
    return ref.arena;
  }
  Node& node(NodeRef ref) {
    return ref.arena == kRootArena ? root : arenas[ref.arena].node(ref.index);
  }
  const Node& node(NodeRef ref) const {
    return ref.arena == kRootArena ? root : arenas[ref.arena].node(ref.index);
  }
  uint8_t child_mask(NodeRef ref) const {
    const Node& n = node(ref);
    return n.children == kNoChildren ? 0 : arenas[child_arena(ref)].masks[n.children];
  }
  NodeRef child(NodeRef ref, int i) const {
    return NodeRef{child_arena(ref), node(ref).children * 8 + static_cast<uint32_t>(i)};
  }
  bool has_children(NodeRef ref) const { return node(ref).children != kNoChildren; }

  /// OctoMap's pruneNode: collapses 8 equal leaf children into `ref`.
  bool prune_node(NodeRef ref);
  /// OctoMap's updateOccupancyChildren: the max of the existing children.
  void set_max_of_children(NodeRef ref);
  /// OctoMap's expandNode: 8 children holding copies of the node's value.
  void expand_node(NodeRef ref);
  void clear();
};

/// The library's way into an Octree's private members (for stage 3 and other code in src/).
struct OctreeAccess {
  static OctreeStorage& storage(Octree& tree) { return *tree.impl_; }
  static const OctreeStorage& storage(const Octree& tree) { return *tree.impl_; }
};

}  // namespace octoray::detail
