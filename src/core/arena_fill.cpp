// SPDX-License-Identifier: BSD-3-Clause
#include "core/arena_fill.hpp"

#include <algorithm>
#include <cstring>

namespace octoray::detail {

ArenaFill::ArenaFill(Arena& arena, int threads) : arena_(arena), runs_(static_cast<std::size_t>(threads)) {}

void ArenaFill::take_run(Run& run) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const uint32_t first = taken_blocks_;
  taken_blocks_ += kSegmentBlocks;
  const std::size_t chunk = first >> Arena::kChunkShift;
  if (chunk == arena_.chunks.size()) {
    // Reserved whole and never grown: the nodes handed out stay put. Moving the Chunk
    // objects as `chunks` grows moves no nodes.
    arena_.chunks.emplace_back().reserve(std::size_t{8} * Arena::kChunkBlocks);
    chunk_masks_.push_back(std::make_unique<uint8_t[]>(Arena::kChunkBlocks));
  }
  run.next = first;
  run.end = first + kSegmentBlocks;
  run.chunk_nodes = arena_.chunks[chunk].data();
  run.chunk_masks = chunk_masks_[chunk].get();
}

void ArenaFill::finish() {
  // A run that ends where the taken blocks end gives its unused end back; that can make
  // another run the last one.
  for (bool gave_back = true; gave_back;) {
    gave_back = false;
    for (Run& run : runs_) {
      if (run.next < run.end && run.end == taken_blocks_) {
        taken_blocks_ = run.next;
        run.end = run.next;
        gave_back = true;
      }
    }
  }
  for (Run& run : runs_) {
    for (uint32_t block = run.next; block < run.end; ++block) {
      // Their masks are 0; allocate_block writes the nodes again when it reuses them.
      Node* nodes = run.chunk_nodes + std::size_t{block & (Arena::kChunkBlocks - 1)} * 8;
      for (int i = 0; i < 8; ++i) nodes[i] = Node{};
      arena_.free_blocks.push_back(block);
    }
  }
  const std::size_t chunk_count = (std::size_t{taken_blocks_} + Arena::kChunkBlocks - 1) >> Arena::kChunkShift;
  arena_.chunks.resize(chunk_count);
  arena_.masks.resize(taken_blocks_);
  for (std::size_t chunk = 0; chunk < chunk_count; ++chunk) {
    const std::size_t first = chunk << Arena::kChunkShift;
    const std::size_t blocks = std::min<std::size_t>(Arena::kChunkBlocks, taken_blocks_ - first);
    std::memcpy(arena_.masks.data() + first, chunk_masks_[chunk].get(), blocks);
    arena_.chunks[chunk].resize(blocks * 8);  // the nodes are written: sizing writes none
  }
  if (chunk_count == 1) arena_.chunks[0].shrink_to_fit();
}

}  // namespace octoray::detail
