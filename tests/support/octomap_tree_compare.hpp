// SPDX-License-Identifier: BSD-3-Clause
// Comparing two OctoMap trees of any node type as a user would: operator==, the .ot bytes,
// size(), getNumLeafNodes() and the changed keys of change detection.
#pragma once

#include <octomap/Pointcloud.h>
#include <octomap/octomap_types.h>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace octoray::test {

/// Every `stride`-th point as an OctoMap cloud.
inline octomap::Pointcloud to_pointcloud(const std::vector<Eigen::Vector3f>& points, std::size_t stride = 1) {
  octomap::Pointcloud cloud;
  for (std::size_t i = 0; i < points.size(); i += stride) cloud.push_back(points[i].x(), points[i].y(), points[i].z());
  return cloud;
}

inline octomap::point3d to_point3d(const Eigen::Vector3f& p) { return octomap::point3d(p.x(), p.y(), p.z()); }

template <class Tree>
std::string ot_bytes(const Tree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

template <class Tree>
std::map<std::tuple<int, int, int>, bool> changed_keys(const Tree& tree) {
  std::map<std::tuple<int, int, int>, bool> keys;
  for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it)
    keys[{it->first[0], it->first[1], it->first[2]}] = it->second;
  return keys;
}

template <class Tree>
void expect_same_tree(const Tree& expected, const Tree& actual, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(expected.size(), actual.size());
  EXPECT_EQ(expected.getNumLeafNodes(), actual.getNumLeafNodes());
  EXPECT_TRUE(expected == actual);
  EXPECT_TRUE(ot_bytes(expected) == ot_bytes(actual)) << "the .ot bytes differ";
  EXPECT_EQ(changed_keys(expected), changed_keys(actual));
}

}  // namespace octoray::test
