// SPDX-License-Identifier: BSD-3-Clause
// The lanes' log of free words against KeyCollector::add_free of the same keys: words of one
// brick and of several, one word appended again with other bits, the same bit twice, and
// more words than the log holds (written into the bricks before the walk ends).
#include "core/free_word_log.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace octoray::detail {
namespace {

uint64_t word_key_of(const Key& key) {
  return uint64_t{static_cast<uint16_t>(key.x >> 2)} | (uint64_t{static_cast<uint16_t>(key.y >> 2)} << 16) |
         (uint64_t{static_cast<uint16_t>(key.z >> 2)} << 32);
}

/// The bit of `key` in its word: Morton order of the low 2 bits of x, y, z.
uint64_t word_bit_of(const Key& key) {
  return uint64_t{1} << (morton_code(Key{uint16_t(key.x & 3), uint16_t(key.y & 3), uint16_t(key.z & 3)}) & 63);
}

/// Appends each key as a word of its own, `per_append` words at a time.
void append_keys(FreeWordLog& log, const std::vector<Key>& keys, std::size_t per_append) {
  for (std::size_t first = 0; first < keys.size(); first += per_append) {
    const std::size_t count = std::min(per_append, keys.size() - first);
    for (std::size_t i = 0; i < count; ++i) {
      log.next_keys()[i] = word_key_of(keys[first + i]);
      log.next_bits()[i] = word_bit_of(keys[first + i]);
    }
    log.append(count);
  }
}

UpdateList logged(const std::vector<Key>& keys, std::size_t per_append) {
  KeyCollector collector;
  FreeWordLog log(collector);
  append_keys(log, keys, per_append);
  log.write_to_bricks();
  UpdateList updates;
  collector.extract_sorted(updates);
  return updates;
}

UpdateList added(const std::vector<Key>& keys) {
  KeyCollector collector;
  for (const Key& key : keys) collector.add_free(key);
  UpdateList updates;
  collector.extract_sorted(updates);
  return updates;
}

TEST(FreeWordLog, WordsReachTheirBricksAsAddFreeWould) {
  std::vector<Key> keys;
  // Every voxel of one word, one brick's words, a word of the next brick in each axis.
  for (uint16_t x = 0; x < 4; ++x)
    for (uint16_t y = 0; y < 4; ++y)
      for (uint16_t z = 0; z < 4; ++z) keys.push_back(Key{uint16_t(32768 + x), uint16_t(32768 + y), uint16_t(32768 + z)});
  for (uint16_t w = 0; w < 8; ++w)
    keys.push_back(Key{uint16_t(32768 + 4 * (w & 1) + 1), uint16_t(32768 + 2 * (w & 2) + 2), uint16_t(32768 + (w & 4) + 3)});
  keys.push_back(Key{32776, 32768, 32768}), keys.push_back(Key{32768, 32776, 32768});
  keys.push_back(Key{32768, 32768, 32776}), keys.push_back(Key{0, 65535, 12345});
  keys.push_back(keys.front());  // the same bit again
  const UpdateList expected = added(keys);
  for (const std::size_t per_append : {std::size_t{1}, std::size_t{3}, FreeWordLog::kStepSlots})
    EXPECT_TRUE(logged(keys, per_append) == expected) << per_append << " words an append";
}

TEST(FreeWordLog, MoreWordsThanTheLogHolds) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> offset(-60, 60);
  std::vector<Key> keys;
  for (std::size_t i = 0; i < 5 * FreeWordLog::kCapacity + 3; ++i)
    keys.push_back(Key{uint16_t(32768 + offset(rng)), uint16_t(32768 + offset(rng)), uint16_t(32768 + offset(rng) / 8)});
  const UpdateList expected = added(keys);
  EXPECT_TRUE(logged(keys, FreeWordLog::kStepSlots) == expected);
  EXPECT_TRUE(logged(keys, 5) == expected);
}

}  // namespace
}  // namespace octoray::detail
