// SPDX-License-Identifier: BSD-3-Clause
// The octree's chunk storage: elements survive every way a chunk grows, shrinks and is
// copied; past the heap buffer a chunk never moves again (the walks of stage 3 keep node
// pointers while other walks allocate); its memory counts what it holds.
#include "core/chunk_buffer.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace octoray::detail {
namespace {

using Chunk = ChunkBuffer<uint64_t>;

void fill(Chunk& chunk, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to; ++i) chunk.data()[i] = i * 2654435761u;
}

void expect_filled(const Chunk& chunk, std::size_t count) {
  ASSERT_GE(chunk.size(), count);
  for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(chunk.data()[i], i * 2654435761u) << "element " << i;
}

TEST(ChunkBuffer, GrowingKeepsTheElementsAndStopsMovingPastTheHeapBuffer) {
  Chunk chunk;
  std::size_t written = 0;
  const uint64_t* mapped_data = nullptr;
  // Grown as Arena::allocate_block grows it: a block (8 nodes) at a time.
  while (written < Chunk::kMaxSize) {
    chunk.resize(written + 8);
    fill(chunk, written, written + 8);
    written += 8;
    if (written > Chunk::kHeapSize) {
      if (mapped_data == nullptr) mapped_data = chunk.data();
      ASSERT_EQ(chunk.data(), mapped_data) << "moved at " << written << " elements";
    }
  }
  expect_filled(chunk, written);
  EXPECT_EQ(chunk.capacity(), Chunk::kMaxSize);
  EXPECT_EQ(chunk.memory_bytes(), kHugePageBytes);
}

TEST(ChunkBuffer, MemoryCountsTheHeapBufferOrThePagesWritten) {
  Chunk chunk;
  chunk.resize(100);
  EXPECT_EQ(chunk.memory_bytes(), chunk.capacity() * sizeof(uint64_t));
  EXPECT_LE(chunk.capacity(), Chunk::kHeapSize);
  chunk.resize(Chunk::kHeapSize + 1);  // now mapped, its pages taken as they are written
  EXPECT_EQ(chunk.memory_bytes(), (std::size_t{64} << 10) + 4096);
  Chunk whole;
  whole.reserve(Chunk::kMaxSize);  // huge pages at once
  EXPECT_EQ(whole.memory_bytes(), kHugePageBytes);
}

TEST(ChunkBuffer, ShrinkingAWholeChunkKeepsItsElementsInLessMemory) {
  for (const std::size_t count : {std::size_t{0}, std::size_t{40}, Chunk::kHeapSize, Chunk::kHeapSize + 8, 100000ul}) {
    Chunk chunk;
    chunk.reserve(Chunk::kMaxSize);
    chunk.resize(count);
    fill(chunk, 0, count);
    chunk.shrink_to_fit();
    SCOPED_TRACE(count);
    expect_filled(chunk, count);
    EXPECT_EQ(chunk.size(), count);
    EXPECT_LT(chunk.memory_bytes(), kHugePageBytes);
    EXPECT_GE(chunk.memory_bytes(), count * sizeof(uint64_t));
  }
}

TEST(ChunkBuffer, CopiesAndMovesHoldTheSameElements) {
  for (const std::size_t count : {std::size_t{24}, Chunk::kHeapSize + 8, Chunk::kMaxSize}) {
    Chunk chunk;
    if (count == Chunk::kMaxSize) chunk.reserve(count);
    chunk.resize(count);
    fill(chunk, 0, count);
    SCOPED_TRACE(count);
    Chunk copy(chunk);
    expect_filled(copy, count);
    EXPECT_NE(copy.data(), chunk.data());
    EXPECT_EQ(copy.memory_bytes(), chunk.memory_bytes());
    const uint64_t* data = chunk.data();
    Chunk moved(std::move(chunk));
    EXPECT_EQ(moved.data(), data);
    expect_filled(moved, count);
    copy = std::move(moved);
    expect_filled(copy, count);
  }
}

}  // namespace
}  // namespace octoray::detail
