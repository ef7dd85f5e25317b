// SPDX-License-Identifier: BSD-3-Clause
#include "core/key_collector.hpp"

#include <algorithm>
#include <bit>
#include <numeric>

namespace octoray::detail {

namespace {
constexpr std::size_t kInitialSlots = 1 << 12;

uint64_t brick_code_of(uint64_t packed) {
  const Key brick{uint16_t(packed), uint16_t(packed >> 16), uint16_t(packed >> 32)};
  return morton_code(brick);
}
}  // namespace

const KeyCollector::LocalBits KeyCollector::kLocalBits = [] {
  LocalBits table{};
  for (unsigned i = 0; i < 512; ++i) {
    const uint64_t morton = morton_code(Key{uint16_t(i & 7), uint16_t((i >> 3) & 7), uint16_t(i >> 6)});
    table.bit[i] = uint64_t{1} << (morton & 63);
    table.word[i] = static_cast<uint8_t>(morton >> 6);
  }
  return table;
}();

KeyCollector::KeyCollector() : slots_(kInitialSlots, Slot{}), slot_mask_(kInitialSlots - 1) {}

void KeyCollector::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  brick_packed_.clear();
  brick_count_ = 0;
  last_packed_ = ~uint64_t{0};
}

std::size_t KeyCollector::memory_bytes() const {
  return slots_.capacity() * sizeof(Slot) +
         brick_packed_.capacity() * sizeof(uint64_t) + brick_chunks_.size() * kChunkBricks * sizeof(Brick);
}

KeyCollector::Brick& KeyCollector::find_or_insert(uint64_t packed) {
  for (std::size_t slot = slot_of(packed, slot_mask_);; slot = (slot + 1) & slot_mask_) {
    if (slots_[slot].packed_plus_one == packed + 1) return *slots_[slot].brick;
    if (slots_[slot].packed_plus_one == 0) {
      if (brick_count_ == brick_chunks_.size() * kChunkBricks) add_chunk();
      Brick& brick = brick_ref(brick_count_++);
      brick = Brick{};  // a brick's first write (or a kept chunk's old bits)
      slots_[slot] = Slot{packed + 1, &brick};
      brick_packed_.push_back(packed);
      if (4 * brick_count_ > slots_.size()) grow();  // keep the load under a quarter
      return brick;
    }
  }
}

void KeyCollector::add_chunk() {
  constexpr std::size_t bytes = kChunkBricks * sizeof(Brick);
  void* chunk = ::operator new(bytes, std::align_val_t(kHugePageBytes));
  if (!brick_chunks_.empty()) advise_huge_pages(chunk, bytes);
  // Brick is an implicit-lifetime aggregate: its objects begin in this storage when written.
  brick_chunks_.emplace_back(static_cast<Brick*>(chunk));
}

void KeyCollector::grow() {
  const std::size_t size = slots_.size() * 2;
  slots_.clear();
  reserve_with_huge_pages(slots_, size);
  slots_.assign(size, Slot{});
  slot_mask_ = size - 1;
  for (std::size_t index = 0; index < brick_packed_.size(); ++index) {
    std::size_t slot = slot_of(brick_packed_[index], slot_mask_);
    while (slots_[slot].packed_plus_one != 0) slot = (slot + 1) & slot_mask_;
    slots_[slot] = Slot{brick_packed_[index] + 1, &brick_ref(index)};
  }
}

namespace {
template <class Popcount>
std::size_t count_bits(const KeyCollector::Brick& brick, Popcount popcount) {
  std::size_t count = 0;
  for (unsigned word = 0; word < 8; ++word)
    count += static_cast<std::size_t>(popcount(brick.free_bits[word] | brick.occupied_bits[word]));
  return count;
}

// Baseline x86-64 has no popcnt instruction: std::popcount is a libgcc call there.
[[gnu::target("popcnt")]] std::size_t count_bits_popcnt(const KeyCollector::Brick& brick) {
  return count_bits(brick, [](uint64_t word) { return __builtin_popcountll(word); });
}
}  // namespace

std::size_t brick_update_count(const KeyCollector::Brick& brick) {
  static const bool has_popcnt = __builtin_cpu_supports("popcnt");
  if (has_popcnt) return count_bits_popcnt(brick);
  return count_bits(brick, [](uint64_t word) { return std::popcount(word); });
}

VoxelUpdate* emit_brick_updates(uint64_t brick_code, const KeyCollector::Brick& brick, VoxelUpdate* out) {
  for (unsigned word = 0; word < 8; ++word) {
    const uint64_t occupied = brick.occupied_bits[word];
    uint64_t any = occupied | brick.free_bits[word];
    while (any != 0) {
      const unsigned bit = static_cast<unsigned>(std::countr_zero(any));
      any &= any - 1;
      const uint64_t morton = (brick_code << 9) | (word << 6) | bit;
      *out++ = (morton << 1) | ((occupied >> bit) & 1);
    }
  }
  return out;
}

std::vector<uint64_t> KeyCollector::brick_codes() const {
  std::vector<uint64_t> codes(brick_packed_.size());
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = brick_code_of(brick_packed_[i]);
  return codes;
}

void KeyCollector::extract_sorted(UpdateList& out) const {
  const std::vector<uint64_t> codes = brick_codes();
  std::vector<uint32_t> order(codes.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return codes[a] < codes[b]; });
  std::size_t count = 0;
  for (std::size_t i = 0; i < brick_count_; ++i) count += brick_update_count(brick(i));
  const std::size_t first = out.size();
  reserve_with_huge_pages(out, first + count);
  out.resize(first + count);
  VoxelUpdate* end = out.data() + first;
  for (uint32_t index : order) end = emit_brick_updates(codes[index], brick(index), end);
}

}  // namespace octoray::detail
