// SPDX-License-Identifier: BSD-3-Clause
#include "core/octree_storage.hpp"
#include "core/ray_keys.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace octoray {

using detail::kNoChildren;
using detail::kRootArena;
using detail::Node;

namespace {
constexpr NodeRef kRootRef{kRootArena, 0};

int child_index_at(const Key& key, int depth) {
  const int bit = kTreeDepth - 1 - depth;
  return ((key.x >> bit) & 1) | (((key.y >> bit) & 1) << 1) | (((key.z >> bit) & 1) << 2);
}
}  // namespace

Octree::Octree(double resolution_m, const LogOddsParams& params)
    : resolution_m_(resolution_m), params_(params), impl_(std::make_unique<detail::OctreeStorage>()) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("octree resolution must be > 0");
}
Octree::Octree(const Octree& other)
    : resolution_m_(other.resolution_m_), params_(other.params_),
      impl_(std::make_unique<detail::OctreeStorage>(*other.impl_)) {}
Octree& Octree::operator=(const Octree& other) {
  if (this != &other) *this = Octree(other);
  return *this;
}
Octree::Octree(Octree&&) noexcept = default;
Octree& Octree::operator=(Octree&&) noexcept = default;
Octree::~Octree() = default;

bool Octree::empty() const { return !impl_->has_root; }

std::optional<NodeRef> Octree::root() const {
  if (!impl_->has_root) return std::nullopt;
  return kRootRef;
}
bool Octree::has_children(NodeRef node) const { return impl_->has_children(node); }
bool Octree::child_exists(NodeRef node, int child_index) const {
  return (impl_->child_mask(node) >> child_index) & 1;
}
NodeRef Octree::child(NodeRef node, int child_index) const {
  return impl_->child(node, child_index);
}
float Octree::log_odds(NodeRef node) const { return impl_->node(node).log_odds; }
void Octree::set_log_odds(NodeRef node, float log_odds) { impl_->node(node).log_odds = log_odds; }

std::optional<NodeHit> Octree::search(const Key& key, int max_depth) const {
  if (!impl_->has_root) return std::nullopt;
  max_depth = std::clamp(max_depth, 0, kTreeDepth);
  NodeRef ref = kRootRef;
  for (int depth = 0; depth < max_depth; ++depth) {
    const int pos = child_index_at(key, depth);
    if (child_exists(ref, pos)) {
      ref = impl_->child(ref, pos);
    } else if (!impl_->has_children(ref)) {
      return NodeHit{ref, impl_->node(ref).log_odds, depth};  // a pruned leaf covers key
    } else {
      return std::nullopt;
    }
  }
  return NodeHit{ref, impl_->node(ref).log_odds, max_depth};
}

std::optional<NodeHit> Octree::search(const Eigen::Vector3d& point_m, int max_depth) const {
  const auto key = detail::point_to_key(point_m, 1.0 / resolution_m_);
  if (!key) return std::nullopt;
  return search(*key, max_depth);
}

namespace {
template <class Visit>
void visit_leaves(const detail::OctreeStorage& impl, NodeRef ref, int depth, Key key, Visit& visit) {
  const uint8_t mask = impl.child_mask(ref);
  if (mask == 0) {
    // `key` is the node's lower corner; OctoMap names a node by the voxel at its centre.
    if (depth < kTreeDepth) {
      const auto half = static_cast<uint16_t>(1u << (kTreeDepth - 1 - depth));
      key = Key{uint16_t(key.x | half), uint16_t(key.y | half), uint16_t(key.z | half)};
    }
    visit(Leaf{key, depth, impl.node(ref).log_odds});
    return;
  }
  const int bit = kTreeDepth - 1 - depth;
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    Key child_key = key;
    child_key.x |= static_cast<uint16_t>((i & 1) << bit);
    child_key.y |= static_cast<uint16_t>(((i >> 1) & 1) << bit);
    child_key.z |= static_cast<uint16_t>(((i >> 2) & 1) << bit);
    visit_leaves(impl, impl.child(ref, i), depth + 1, child_key, visit);
  }
}

void visit_preorder(const detail::OctreeStorage& impl, NodeRef ref,
                    const std::function<void(const PreorderNode&)>& visit) {
  const uint8_t mask = impl.child_mask(ref);
  visit(PreorderNode{impl.node(ref).log_odds, mask});
  for (int i = 0; i < 8; ++i)
    if ((mask >> i) & 1) visit_preorder(impl, impl.child(ref, i), visit);
}
}  // namespace

void Octree::for_each_leaf(const std::function<void(const Leaf&)>& visit) const {
  if (impl_->has_root) visit_leaves(*impl_, kRootRef, 0, Key{}, visit);
}

void Octree::for_each_node_preorder(const std::function<void(const PreorderNode&)>& visit) const {
  if (impl_->has_root) visit_preorder(*impl_, kRootRef, visit);
}

namespace {
void read_children(detail::OctreeStorage& impl, NodeRef ref, uint8_t mask,
                   const std::function<PreorderNode()>& next, int depth) {
  if (mask == 0) return;
  if (depth >= kTreeDepth) throw std::runtime_error("node below the finest tree level");
  const uint32_t arena = detail::OctreeStorage::child_arena(ref);
  const uint32_t block = impl.arenas[arena].allocate_block(mask, 0.0f);
  impl.node(ref).children = block;
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    const PreorderNode read = next();
    const NodeRef child_ref = impl.child(ref, i);
    impl.node(child_ref).log_odds = read.log_odds;
    read_children(impl, child_ref, read.child_mask, next, depth + 1);
  }
}
}  // namespace

Octree Octree::from_preorder(double resolution_m, const LogOddsParams& params,
                             const std::function<PreorderNode()>& next) {
  Octree tree(resolution_m, params);
  const PreorderNode root = next();
  tree.impl_->has_root = true;
  tree.impl_->root.log_odds = root.log_odds;
  read_children(*tree.impl_, kRootRef, root.child_mask, next, 0);
  return tree;
}

std::size_t Octree::node_count() const {
  std::size_t count = impl_->has_root ? 1 : 0;
  for (const auto& arena : impl_->arenas)
    for (uint8_t mask : arena.masks) count += std::popcount(mask);
  return count;
}

std::size_t Octree::leaf_count() const {
  // Each block in use holds the children of one inner node: no walk over the nodes.
  std::size_t inner = 0;
  for (const auto& arena : impl_->arenas) inner += arena.masks.size() - arena.free_blocks.size();
  return node_count() - inner;
}

std::size_t Octree::memory_bytes() const {
  std::size_t bytes = sizeof(Octree) + sizeof(detail::OctreeStorage);
  for (const auto& arena : impl_->arenas) bytes += arena.memory_bytes();
  return bytes;
}

std::optional<Bounds> Octree::metric_bounds() const {
  if (!impl_->has_root) return std::nullopt;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for_each_leaf([&](const Leaf& leaf) {
    const int size_keys = 1 << (kTreeDepth - leaf.depth);
    const double size_m = resolution_m_ * size_keys;
    for (int axis = 0; axis < 3; ++axis) {
      const int low_key = leaf.key[axis] & ~(size_keys - 1);
      const double low_m = (low_key - kTreeMaxVal) * resolution_m_;
      lo[axis] = std::min(lo[axis], low_m);
      hi[axis] = std::max(hi[axis], low_m + size_m);
    }
  });
  return Bounds{lo, hi};
}

namespace {
bool same_subtree(const detail::OctreeStorage& a, NodeRef ra, const detail::OctreeStorage& b, NodeRef rb) {
  const float va = a.node(ra).log_odds, vb = b.node(rb).log_odds;
  if (std::memcmp(&va, &vb, sizeof(float)) != 0) return false;
  const uint8_t mask = a.child_mask(ra);
  if (mask != b.child_mask(rb)) return false;
  for (int i = 0; i < 8; ++i)
    if (((mask >> i) & 1) && !same_subtree(a, a.child(ra, i), b, b.child(rb, i))) return false;
  return true;
}
}  // namespace

bool operator==(const Octree& a, const Octree& b) {
  if (a.resolution_m_ != b.resolution_m_) return false;
  if (a.impl_->has_root != b.impl_->has_root) return false;
  return !a.impl_->has_root || same_subtree(*a.impl_, kRootRef, *b.impl_, kRootRef);
}

}  // namespace octoray
