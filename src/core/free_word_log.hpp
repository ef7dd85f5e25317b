// SPDX-License-Identifier: BSD-3-Clause
// Stage 2 deferred: the lanes (lane_words.hpp, lane_words_avx512.hpp) collect each ray's
// free bits per 64-bit word of a brick (4x4x4 voxels, about four steps of a ray) in
// registers, and append a word to this log when a lane steps out of it. The log is written
// into KeyCollector's bricks in batches: there each word costs a first-slot probe and one
// OR, in a plain loop of its own rather than among the lanes' register work.
// Words are only ever ORed, so the order and the repeats of the log change no bit.
#pragma once

#include "core/key_collector.hpp"

#include <cstddef>
#include <cstdint>

namespace octoray::detail {

/// A word's key: a voxel key (16-bit fields x, y, z of a 64-bit word) shifted right by 2 in
/// each field; its fields' low bits pick the word in the brick, the rest is the brick.
constexpr uint64_t kNoWordKey = ~uint64_t{0};  ///< no word's key: fields are at most 0x3FFF

class FreeWordLog {
 public:
  static constexpr std::size_t kCapacity = 1024;
  /// A step appends at most eight words, as eight full-width slots.
  static constexpr std::size_t kStepSlots = 8;

  explicit FreeWordLog(KeyCollector& collector) : collector_(collector) {}

  /// Where the next words go: kStepSlots slots are always writable there.
  uint64_t* next_keys() { return word_keys_ + count_; }
  uint64_t* next_bits() { return bits_ + count_; }
  /// Keeps the first `count` of the slots just written, writing the log into the bricks
  /// when a next step's words might not fit.
  void append(std::size_t count) {
    count_ += count;
    if (count_ > kCapacity) [[unlikely]]
      write_to_bricks();
  }

  /// ORs every word of the log into its brick's free bits, and empties the log.
  void write_to_bricks();

 private:
  KeyCollector& collector_;
  std::size_t count_ = 0;
  alignas(64) uint64_t word_keys_[kCapacity + kStepSlots];
  alignas(64) uint64_t bits_[kCapacity + kStepSlots];
};

}  // namespace octoray::detail
