// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/octree.hpp>

#include <gtest/gtest.h>

namespace octoray {
namespace {

TEST(Key, MortonRoundTrip) {
  const Key key{12345, 65535, 7};
  EXPECT_EQ(key_from_morton(morton_code(key)), key);
}

}  // namespace
}  // namespace octoray
