// SPDX-License-Identifier: BSD-3-Clause
#include "core/free_word_log.hpp"

namespace octoray::detail {

void FreeWordLog::write_to_bricks() {
  for (std::size_t i = 0; i < count_; ++i) {
    const uint64_t word_key = word_keys_[i];
    // The brick is the fields >> 1 (key >> 3, packed as brick_at takes it); the word is the
    // Morton order of the fields' low bits, x | y << 1 | z << 2, as KeyCollector's.
    const uint64_t brick = (word_key >> 1) & 0x00007FFF7FFF7FFFull;
    const unsigned word = static_cast<unsigned>((word_key & 1) | ((word_key >> 15) & 2) | ((word_key >> 30) & 4));
    collector_.brick_at(brick).free_bits[word] |= bits_[i];
  }
  count_ = 0;
}

}  // namespace octoray::detail
