// SPDX-License-Identifier: BSD-3-Clause
// Key <-> coordinate conversions at any depth and occupancy at a point, with OcTree's
// formulas (OcTreeBaseImpl: coordToKeyChecked, adjustKeyAtDepth, keyToCoord, getNodeSize).
#include "core/octree_storage.hpp"
#include "core/ray_keys.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace octoray {

namespace {
void check_depth(int depth) {
  if (depth < 0 || depth > kTreeDepth)
    throw std::invalid_argument("tree depth must be 0 to 16 (got " + std::to_string(depth) + ")");
}

uint16_t adjust_at_depth(uint16_t key, int depth) {
  const int diff = kTreeDepth - depth;
  if (diff == 0) return key;
  // Integer arithmetic as OctoMap's, truncated to a key (depth 0 wraps to 0 there too).
  return static_cast<uint16_t>((((static_cast<int>(key) - kTreeMaxVal) >> diff) << diff) + (1 << (diff - 1)) +
                               kTreeMaxVal);
}

double coord_at_depth(uint16_t key, int depth, double resolution_m) {
  if (depth == 0) return 0.0;
  if (depth == kTreeDepth) return key_to_coord(key, resolution_m);
  const double keys_per_node = static_cast<double>(1 << (kTreeDepth - depth));
  const double node_size_m = resolution_m * keys_per_node;
  return (std::floor((static_cast<double>(key) - static_cast<double>(kTreeMaxVal)) / keys_per_node) + 0.5) *
         node_size_m;
}
}  // namespace

std::optional<Key> Octree::coord_to_key(const Eigen::Vector3d& point_m) const {
  return detail::point_to_key(point_m, 1.0 / resolution_m_);
}

std::optional<Key> Octree::coord_to_key(const Eigen::Vector3d& point_m, int depth) const {
  check_depth(depth);
  const auto key = coord_to_key(point_m);
  if (!key) return std::nullopt;
  return adjust_key_at_depth(*key, depth);
}

Key Octree::adjust_key_at_depth(const Key& key, int depth) {
  check_depth(depth);
  return Key{adjust_at_depth(key.x, depth), adjust_at_depth(key.y, depth), adjust_at_depth(key.z, depth)};
}

Eigen::Vector3d Octree::key_to_coord(const Key& key) const {
  return {octoray::key_to_coord(key.x, resolution_m_), octoray::key_to_coord(key.y, resolution_m_),
          octoray::key_to_coord(key.z, resolution_m_)};
}

Eigen::Vector3d Octree::key_to_coord(const Key& key, int depth) const {
  check_depth(depth);
  return {coord_at_depth(key.x, depth, resolution_m_), coord_at_depth(key.y, depth, resolution_m_),
          coord_at_depth(key.z, depth, resolution_m_)};
}

double Octree::node_size_m(int depth) const {
  check_depth(depth);
  return resolution_m_ * static_cast<double>(1 << (kTreeDepth - depth));
}

std::optional<double> Octree::occupancy(const Eigen::Vector3d& point_m) const {
  const auto node = search(point_m);
  if (!node) return std::nullopt;
  return probability(node->log_odds);
}

}  // namespace octoray
