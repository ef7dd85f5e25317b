// SPDX-License-Identifier: BSD-3-Clause
// The host sort of unordered device output equals std::sort, and the merge of several
// table flushes keeps one update per key with occupied winning.
#include "core/update_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace octoray::detail {
namespace {

TEST(UpdateSort, RadixSortEqualsStdSort) {
  std::mt19937_64 rng(3);
  for (const uint64_t spread : {uint64_t{0}, uint64_t{1} << 9, uint64_t{1} << 30, ~uint64_t{0} >> 15}) {
    UpdateList updates(20000);
    const uint64_t base = rng() >> 16;
    for (auto& u : updates) u = spread == 0 ? base : (base + rng() % spread) & (~uint64_t{0} >> 15);
    UpdateList expected = updates, scratch;
    std::sort(expected.begin(), expected.end());
    radix_sort_updates(updates, scratch);
    EXPECT_EQ(updates, expected) << "spread " << spread;
  }
}

TEST(UpdateSort, UniqueKeepsOccupied) {
  const Key a{1, 2, 3}, b{4, 5, 6}, c{7, 8, 9};
  UpdateList updates = {make_update(a, false), make_update(a, true), make_update(a, false),
                                      make_update(b, false), make_update(b, false), make_update(c, true)};
  std::sort(updates.begin(), updates.end());
  unique_occupied_wins(updates);
  UpdateList expected = {make_update(a, true), make_update(b, false), make_update(c, true)};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(updates, expected);
}

}  // namespace
}  // namespace octoray::detail
