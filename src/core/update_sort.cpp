// SPDX-License-Identifier: BSD-3-Clause
#include "core/update_sort.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <utility>

namespace octoray::detail {

namespace {
constexpr int kDigitBits = 11;  // 2048 counters per pass stay in L1
constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
}  // namespace

void radix_sort_updates(UpdateList& updates, UpdateList& scratch) {
  if (updates.size() < 2) return;
  // One scan's keys share their high Morton bits: only sort the bits that differ.
  uint64_t varying = 0;
  for (const VoxelUpdate u : updates) varying |= u ^ updates.front();
  const int bits = 64 - std::countl_zero(varying);
  const int passes = (bits + kDigitBits - 1) / kDigitBits;
  if (passes == 0) return;

  std::vector<std::array<std::size_t, kBuckets>> counts(static_cast<std::size_t>(passes));
  for (auto& c : counts) c.fill(0);
  for (const VoxelUpdate u : updates)
    for (int p = 0; p < passes; ++p) ++counts[p][(u >> (p * kDigitBits)) & (kBuckets - 1)];

  scratch.resize(updates.size());
  for (int p = 0; p < passes; ++p) {
    std::size_t offset = 0;
    for (std::size_t& c : counts[p]) offset += std::exchange(c, offset);
    for (const VoxelUpdate u : updates) scratch[counts[p][(u >> (p * kDigitBits)) & (kBuckets - 1)]++] = u;
    updates.swap(scratch);
  }
}

void unique_occupied_wins(UpdateList& sorted_updates) {
  // Equal keys are adjacent with the free update (bit 0 clear) first: keep the last.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < sorted_updates.size(); ++i) {
    if (i + 1 < sorted_updates.size() && (sorted_updates[i + 1] >> 1) == (sorted_updates[i] >> 1)) continue;
    sorted_updates[kept++] = sorted_updates[i];
  }
  sorted_updates.resize(kept);
}

}  // namespace octoray::detail
