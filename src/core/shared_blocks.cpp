// SPDX-License-Identifier: BSD-3-Clause
#include "core/shared_blocks.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace octoray::detail {

namespace {
constexpr std::size_t kWholeChunkNodes = std::size_t{8} * Arena::kChunkBlocks;
}

SharedBlocks::SharedBlocks(Arena& arena, std::size_t max_fresh_blocks)
    : arena_(arena), arena_blocks_(static_cast<uint32_t>(arena.masks.size())), next_fresh_(arena_blocks_) {
  // Block indices are 32-bit (kNoChildren is the largest); more blocks than that no walk takes.
  constexpr std::size_t kMaxBlocks = std::numeric_limits<uint32_t>::max() / 8;
  fresh_end_ = static_cast<uint32_t>(std::min(kMaxBlocks, next_fresh_ + max_fresh_blocks));
  masks_ = arena_.masks.data();
  // Growing now, while no walk runs, is the last time the last chunk's nodes move.
  if (!arena_.chunks.empty() && arena_.chunks.back().capacity() < kWholeChunkNodes)
    arena_.chunks.back().reserve(kWholeChunkNodes);
  const std::size_t chunk_count = (std::size_t{fresh_end_} + Arena::kChunkBlocks - 1) >> Arena::kChunkShift;
  chunk_nodes_.resize(chunk_count, nullptr);
  fresh_masks_.resize(chunk_count);
  for (std::size_t c = 0; c < arena_.chunks.size(); ++c) chunk_nodes_[c] = arena_.chunks[c].data();
}

void SharedBlocks::take_run(std::vector<uint32_t>& run) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<uint32_t>& free_blocks = arena_.free_blocks;
  if (free_taken_ < free_blocks.size()) {
    const std::size_t count = std::min<std::size_t>(kRunBlocks, free_blocks.size() - free_taken_);
    const auto first = free_blocks.end() - static_cast<std::ptrdiff_t>(free_taken_ + count);
    run.insert(run.end(), first, first + static_cast<std::ptrdiff_t>(count));
    free_taken_ += count;
    return;
  }
  const uint32_t chunk = next_fresh_ >> Arena::kChunkShift;
  const uint32_t chunk_first = chunk << Arena::kChunkShift;
  const uint32_t end = std::min({next_fresh_ + kRunBlocks, chunk_first + Arena::kChunkBlocks, fresh_end_});
  if (end == next_fresh_) throw std::logic_error("stage 3 took more blocks than its walks can allocate");
  if (chunk == arena_.chunks.size()) {
    arena_.chunks.emplace_back().reserve(kWholeChunkNodes);  // whole: it never moves
    chunk_nodes_[chunk] = arena_.chunks.back().data();
  }
  if (!fresh_masks_[chunk]) fresh_masks_[chunk] = std::make_unique<uint8_t[]>(Arena::kChunkBlocks);  // zeroed
  // Sizing writes no node: the walks read only the nodes of blocks handed to them. Within
  // the capacity, sizing moves no node that other walks use.
  arena_.chunks[chunk].resize(std::size_t{end - chunk_first} * 8);
  for (uint32_t block = end; block-- > next_fresh_;) run.push_back(block);  // ascending use
  next_fresh_ = end;
}

void SharedBlocks::give_back(const std::vector<uint32_t>& blocks) {
  const std::lock_guard<std::mutex> lock(mutex_);
  given_back_.insert(given_back_.end(), blocks.begin(), blocks.end());
}

void SharedBlocks::finish() {
  arena_.masks.resize(next_fresh_);
  for (uint32_t first = arena_blocks_; first < next_fresh_;) {
    const uint32_t chunk = first >> Arena::kChunkShift;
    const uint32_t end = std::min(next_fresh_, (chunk + 1) << Arena::kChunkShift);
    std::memcpy(arena_.masks.data() + first, fresh_masks_[chunk].get() + (first & (Arena::kChunkBlocks - 1)), end - first);
    first = end;
  }
  arena_.free_blocks.resize(arena_.free_blocks.size() - free_taken_);
  for (const uint32_t block : given_back_) {
    // As Arena::free_block leaves them; allocate_block writes the nodes when it reuses one.
    Node* nodes = chunk_nodes_[block >> Arena::kChunkShift] + std::size_t{block & (Arena::kChunkBlocks - 1)} * 8;
    std::fill(nodes, nodes + 8, Node{});
    arena_.free_blocks.push_back(block);
  }
}

}  // namespace octoray::detail
