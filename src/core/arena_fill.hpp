// SPDX-License-Identifier: BSD-3-Clause
// Filling one empty Arena from several threads at once, for copies that cannot know a
// subtree's size before they have walked it (from_octomap). Arena::allocate_block is for
// one thread: it appends to shared vectors, and the first chunk moves as it grows.
#pragma once

#include "core/octree_storage.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace octoray::detail {

/// Hands out an Arena's blocks to threads, each taking runs of kSegmentBlocks consecutive
/// blocks under a lock and filling them alone. Chunks are reserved whole while filling,
/// so a block's nodes stay where they were handed out; the masks are kept per chunk until
/// finish() gives the arena its masks and chunk sizes. The unused ends of the threads'
/// last runs become free blocks (at most one run per thread).
class ArenaFill {
 public:
  /// Small enough that the free ends stay a small part of a large tree (32 KiB a thread),
  /// large enough that threads seldom take the lock.
  static constexpr uint32_t kSegmentBlocks = 512;
  static_assert(Arena::kChunkBlocks % kSegmentBlocks == 0);

  struct Block {
    uint32_t index;
    Node* nodes;  ///< the block's 8 nodes, which do not move until finish()
  };

  /// `arena` must be empty; `threads` bounds the `thread` argument of allocate().
  ArenaFill(Arena& arena, int threads);

  /// A block holding `mask`, its 8 nodes set to {0, no children}. `thread` is the calling
  /// thread's slot: no two threads may use one slot at the same time.
  Block allocate(uint8_t mask, int thread) {
    Run& run = runs_[static_cast<std::size_t>(thread)];
    if (run.next == run.end) take_run(run);
    const uint32_t in_chunk = run.next & (Arena::kChunkBlocks - 1);
    run.chunk_masks[in_chunk] = mask;
    Node* nodes = run.chunk_nodes + std::size_t{in_chunk} * 8;
    for (int i = 0; i < 8; ++i) nodes[i] = Node{};
    return {run.next++, nodes};
  }

  /// Call once, after every allocate() has returned. A tree within one chunk keeps a
  /// chunk of its own size, as Arena::allocate_block would have grown it.
  void finish();

 private:
  struct alignas(64) Run {  // one cache line each: the threads write their own
    uint32_t next = 0;
    uint32_t end = 0;
    Node* chunk_nodes = nullptr;
    uint8_t* chunk_masks = nullptr;
  };
  void take_run(Run& run);

  Arena& arena_;
  std::mutex mutex_;
  uint32_t taken_blocks_ = 0;  ///< blocks handed out in runs, used or not
  std::vector<std::unique_ptr<uint8_t[]>> chunk_masks_;
  std::vector<Run> runs_;
};

}  // namespace octoray::detail
