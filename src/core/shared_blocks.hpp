// SPDX-License-Identifier: BSD-3-Clause
// One arena's blocks shared by the threads of stage 3 that update disjoint subtrees of it
// at once. Arena::allocate_block is for one thread: it appends to shared vectors and the
// last chunk moves as it grows, under the other threads' nodes.
#pragma once

#include "core/octree_storage.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace octoray::detail {

/// Hands out an arena's free blocks, then fresh ones, in runs of kRunBlocks under a lock.
/// The last chunk is reserved whole and later ones are created whole, and fresh blocks keep
/// their masks in arrays of their own (one a chunk) until finish() appends them to the
/// arena's: no node and no mask moves while the walks run. Blocks freed by a walk are
/// reused by that walk; what it did not use goes back to the arena's free list.
class SharedBlocks {
 public:
  static constexpr uint32_t kRunBlocks = 32;

  /// `max_fresh_blocks` bounds the blocks all walks together allocate (one per level
  /// a walk descends at most); it sizes tables of chunks, not memory for blocks.
  SharedBlocks(Arena& arena, std::size_t max_fresh_blocks);
  SharedBlocks(const SharedBlocks&) = delete;
  SharedBlocks& operator=(const SharedBlocks&) = delete;

  /// One walk's access: the Blocks of update_subtree. One thread at a time uses a Taker.
  class Taker {
   public:
    explicit Taker(SharedBlocks& shared) : shared_(shared) {}
    Taker(const Taker&) = delete;
    Taker& operator=(const Taker&) = delete;
    ~Taker() { shared_.give_back(spare_); }

    Node* nodes(uint32_t block) {
      return shared_.chunk_nodes_[block >> Arena::kChunkShift] + std::size_t{block & (Arena::kChunkBlocks - 1)} * 8;
    }
    uint8_t& mask(uint32_t block) {
      if (block < shared_.arena_blocks_) return shared_.masks_[block];
      return shared_.fresh_masks_[block >> Arena::kChunkShift][block & (Arena::kChunkBlocks - 1)];
    }
    uint32_t allocate(uint8_t mask, float log_odds) {
      if (spare_.empty()) shared_.take_run(spare_);
      const uint32_t block = spare_.back();
      spare_.pop_back();
      this->mask(block) = mask;
      Node* block_nodes = nodes(block);
      for (int i = 0; i < 8; ++i) block_nodes[i] = Node{log_odds, kNoChildren};
      return block;
    }
    void free(uint32_t block) {
      mask(block) = 0;
      spare_.push_back(block);
    }

   private:
    SharedBlocks& shared_;
    std::vector<uint32_t> spare_;  ///< taken or freed, not in use
  };

  /// Call once, after every Taker is gone: the arena's sizes and free list as if its
  /// allocate_block had handed out the same blocks.
  void finish();

 private:
  void take_run(std::vector<uint32_t>& run);
  void give_back(const std::vector<uint32_t>& blocks);

  Arena& arena_;
  std::mutex mutex_;
  // The tables are sized before the walks: they are read without the lock.
  std::vector<Node*> chunk_nodes_;                      ///< each chunk's nodes
  std::vector<std::unique_ptr<uint8_t[]>> fresh_masks_;  ///< by chunk, for fresh blocks
  uint8_t* masks_;                                       ///< the arena's, of its blocks before
  uint32_t arena_blocks_;                                ///< blocks before: in masks_
  uint32_t next_fresh_;                                  ///< first block never handed out
  uint32_t fresh_end_;                                   ///< the tables end here
  std::size_t free_taken_ = 0;                           ///< from the back of arena_.free_blocks
  std::vector<uint32_t> given_back_;
};

}  // namespace octoray::detail
