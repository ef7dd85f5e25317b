// SPDX-License-Identifier: BSD-3-Clause
// Single-voxel updates with OcTree's semantics: updateNode (early exit, expand, clamp,
// prune or max on the way up unless lazy), insertRay, computeRayKeys, and the change
// detection they feed (changed_keys' insert/erase rule).
#include "core/occupancy_update.hpp"
#include "core/octree_storage.hpp"
#include "core/ray_keys.hpp"

#include <algorithm>
#include <array>

namespace octoray {

using detail::kRootArena;
using detail::Node;

NodeHit Octree::update_node(const Key& key, float log_odds_delta, bool lazy) {
  // OctoMap looks the key up first and leaves a node already at the bound untouched.
  if (const auto found = search(key); found && detail::at_bound(found->log_odds, log_odds_delta, params_))
    return *found;

  detail::OctreeStorage& impl = *impl_;
  bool just_created = false;
  if (!impl.has_root) {
    impl.has_root = true;
    impl.root = Node{};
    just_created = true;
  }
  std::array<NodeRef, kTreeDepth + 1> path;
  path[0] = NodeRef{kRootArena, 0};
  for (int depth = 0; depth < kTreeDepth; ++depth) {
    const NodeRef ref = path[depth];
    const int pos = detail::child_index_at(key, depth);
    bool child_created = false;
    if (!((impl.child_mask(ref) >> pos) & 1)) {
      if (!impl.has_children(ref) && !just_created) {
        impl.expand_node(ref);  // a pruned leaf covers the key
      } else {
        auto& arena = impl.arenas[detail::OctreeStorage::child_arena(ref)];
        if (!impl.has_children(ref)) {
          impl.node(ref).children = arena.allocate_block(uint8_t(1u << pos), 0.0f);
        } else {
          arena.masks[impl.node(ref).children] |= uint8_t(1u << pos);
          impl.node(impl.child(ref, pos)) = Node{};
        }
        child_created = true;
      }
    }
    path[depth + 1] = impl.child(ref, pos);
    just_created = child_created;
  }

  Node& leaf = impl.node(path[kTreeDepth]);
  const bool was_occupied = is_occupied(leaf.log_odds);
  leaf.log_odds = detail::add_clamped(leaf.log_odds, log_odds_delta, params_);
  if (impl.changes.enabled && (just_created || was_occupied != is_occupied(leaf.log_odds)))
    impl.changes.record(morton_code(key), just_created);

  NodeHit result{path[kTreeDepth], leaf.log_odds, kTreeDepth};
  if (lazy) return result;
  for (int depth = kTreeDepth - 1; depth >= 0; --depth) {
    if (impl.prune_node(path[depth])) {
      result = NodeHit{path[depth], impl.node(path[depth]).log_odds, depth};  // the leaf is gone
    } else {
      impl.set_max_of_children(path[depth]);
    }
  }
  return result;
}

NodeHit Octree::update_node(const Key& key, bool occupied, bool lazy) {
  return update_node(key, occupied ? params_.hit : params_.miss, lazy);
}

std::optional<NodeHit> Octree::update_node(const Eigen::Vector3d& point_m, float log_odds_delta, bool lazy) {
  const auto key = coord_to_key(point_m);
  if (!key) return std::nullopt;
  return update_node(*key, log_odds_delta, lazy);
}

std::optional<NodeHit> Octree::update_node(const Eigen::Vector3d& point_m, bool occupied, bool lazy) {
  return update_node(point_m, occupied ? params_.hit : params_.miss, lazy);
}

bool Octree::compute_ray_keys(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& end_m,
                              std::vector<Key>& keys) const {
  keys.clear();
  const auto traversal = detail::make_traversal_params(resolution_m_, -1.0);
  return detail::compute_ray_keys(origin_m, end_m, traversal, [&](const Key& key) { keys.push_back(key); });
}

bool Octree::insert_ray(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& end_m, double max_range_m,
                        bool lazy) {
  std::vector<Key> keys;
  const Eigen::Vector3f offset = end_m - origin_m;
  // insertRay cuts only for max_range > 0 (computeUpdate's "< 0 is unlimited" differs at 0).
  const bool cut = max_range_m > 0 && detail::octomap_norm(offset) > max_range_m;
  Eigen::Vector3f ray_end = end_m;
  if (cut) {
    Eigen::Vector3f direction = offset;  // Vector3::normalized()
    const double norm = detail::octomap_norm(offset);
    if (norm > 0)
      for (int axis = 0; axis < 3; ++axis) direction[axis] /= static_cast<float>(norm);
    for (int axis = 0; axis < 3; ++axis)
      ray_end[axis] = origin_m[axis] + direction[axis] * static_cast<float>(max_range_m);
  }
  if (!compute_ray_keys(origin_m, ray_end, keys)) return false;
  for (const Key& key : keys) update_node(key, false, lazy);
  if (!cut) update_node(Eigen::Vector3d(end_m.cast<double>()), true, lazy);
  return true;
}

void Octree::enable_change_detection(bool enabled) { impl_->changes.enabled = enabled; }
bool Octree::change_detection_enabled() const { return impl_->changes.enabled; }
void Octree::reset_change_detection() { impl_->changes.created_by_morton.clear(); }
std::size_t Octree::changed_key_count() const { return impl_->changes.created_by_morton.size(); }

std::vector<KeyChange> Octree::changed_keys() const {
  std::vector<std::pair<uint64_t, bool>> sorted(impl_->changes.created_by_morton.begin(),
                                                impl_->changes.created_by_morton.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<KeyChange> changes;
  changes.reserve(sorted.size());
  for (const auto& [morton, created] : sorted) changes.push_back(KeyChange{key_from_morton(morton), created});
  return changes;
}

}  // namespace octoray
