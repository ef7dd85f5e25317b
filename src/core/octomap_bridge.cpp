// SPDX-License-Identifier: BSD-3-Clause
// Conversion to and from octomap::OcTree, node for node. Both directions walk the two
// trees' nodes directly, in parallel tasks taken where the tree branches: OctoMap's own
// way in (its .ot stream reader) costs a stream read and a counted insert per node.
#include "core/arena_fill.hpp"
#include "core/octree_storage.hpp"

#include <octomap/OcTree.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <deque>
#include <vector>

namespace octoray {

using detail::Arena;
using detail::ArenaFill;
using detail::kNoChildren;
using detail::kTopArena;
using detail::Node;

namespace {

using OcNode = octomap::OcTreeNode;
using OcChildren = octomap::AbstractOcTreeNode**;

// OctoMap keeps a node's child array protected (its tree class is a friend). A using-
// declaration in a derived class names it publicly, and a pointer to that member applies
// to any OcTreeNode: the array is read and set as OcTreeBaseImpl itself does.
struct NodeChildren : OcNode {
  using octomap::OcTreeDataNode<float>::children;
};
constexpr OcChildren octomap::OcTreeDataNode<float>::*kChildren = &NodeChildren::children;

OcChildren& children_of(OcNode* node) { return node->*kChildren; }
OcChildren children_of(const OcNode* node) { return node->*kChildren; }

// Near the sensor the tree is a chain for several levels (the root's child holds one child
// down to the level where the mapped box splits), so parallel tasks are taken where the
// tree branches: the first level that has at least this many nodes.
constexpr std::size_t kMinTasks = 64;
// Copying from OctoMap splits finer: the last task to end decides the time. The Ouster
// 0.1 m map's first level of 64 nodes has 190, the largest with 3.2 % of the nodes; its
// first of 512 has 874, the largest with 0.46 %.
constexpr std::size_t kMinFromOctomapTasks = 512;

// ---- octoray -> OctoMap

// Nodes and child arrays are allocated as OcTreeBaseImpl allocates them (`new NODE()`,
// `new AbstractOcTreeNode*[8]`), so the tree frees them as its own.
OcNode* new_octomap_node(float log_odds) {
  auto* node = new OcNode();
  node->setLogOdds(log_odds);
  return node;
}

// Copies the descendants of `from` (whose children are in `arena`) below `to`.
void copy_children_to_octomap(const Arena& arena, const Node& from, OcNode* to) {
  if (from.children == kNoChildren) return;
  const uint8_t mask = arena.masks[from.children];
  const Node* kids = arena.block_nodes(from.children);
  OcChildren to_kids = new octomap::AbstractOcTreeNode*[8]();
  children_of(to) = to_kids;
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    OcNode* kid = new_octomap_node(kids[i].log_odds);
    to_kids[i] = kid;
    copy_children_to_octomap(arena, kids[i], kid);
  }
}

struct ToOctomapTask {
  const Arena* arena;  ///< holds the node's children and all its descendants
  const Node* from;
  OcNode* to;
};

// Copies the root and the levels below it down to the first level that has kMinTasks
// nodes (or the deepest), and returns that level's nodes, whose subtrees are left to copy.
std::vector<ToOctomapTask> copy_top_to_octomap(const detail::OctreeStorage& impl, OcNode* root) {
  struct Pending {
    NodeRef ref;
    OcNode* to;
  };
  std::vector<Pending> level{{NodeRef{detail::kRootArena, 0}, root}}, next;
  // At depth 0 and 1 a node's descendants span several arenas; below, only its child arena.
  for (int depth = 0; depth < 2 || (level.size() < kMinTasks && !level.empty()); ++depth) {
    next.clear();
    for (const Pending& p : level) {
      const uint8_t mask = impl.child_mask(p.ref);
      if (mask == 0) continue;
      OcChildren to_kids = new octomap::AbstractOcTreeNode*[8]();
      children_of(p.to) = to_kids;
      for (int i = 0; i < 8; ++i) {
        if (!((mask >> i) & 1)) continue;
        const NodeRef child = impl.child(p.ref, i);
        OcNode* kid = new_octomap_node(impl.node(child).log_odds);
        to_kids[i] = kid;
        next.push_back({child, kid});
      }
    }
    std::swap(level, next);
  }
  std::vector<ToOctomapTask> tasks;
  for (const Pending& p : level)
    tasks.push_back({&impl.arenas[detail::OctreeStorage::child_arena(p.ref)], &impl.node(p.ref), p.to});
  return tasks;
}

// OcTree has setters for probabilities only, and its root and node count are set by its
// own insert and read functions: a derived class sets them as they are.
struct OcTreeBuilder : octomap::OcTree {
  OcTreeBuilder(double resolution_m, const LogOddsParams& params) : OcTree(resolution_m) {
    prob_hit_log = params.hit;
    prob_miss_log = params.miss;
    clamping_thres_min = params.clamp_min;
    clamping_thres_max = params.clamp_max;
    occ_prob_thres_log = params.occupied;
  }
  void adopt(OcNode* new_root, std::size_t node_count) {
    root = new_root;
    tree_size = node_count;
    size_changed = true;
  }
};

// ---- OctoMap -> octoray

uint8_t octomap_child_mask(OcChildren kids) {
  uint8_t mask = 0;
  if (kids != nullptr)
    for (int i = 0; i < 8; ++i) mask |= static_cast<uint8_t>((kids[i] != nullptr ? 1u : 0u) << i);
  return mask;
}

// Copies the children of `from` and their descendants; returns their block.
uint32_t copy_children_from_octomap(const OcNode* from, ArenaFill& fill, int thread) {
  OcChildren kids = children_of(from);
  const uint8_t mask = octomap_child_mask(kids);
  if (mask == 0) return kNoChildren;
  const ArenaFill::Block block = fill.allocate(mask, thread);
  // OctoMap's nodes are visited once each, in pre-order: the order in which its reader and
  // insert allocate them, so the reads stream through memory.
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    const auto* kid = static_cast<const OcNode*>(kids[i]);
    const float log_odds = kid->getLogOdds();
    // Most nodes are leaves: no call for them.
    const uint32_t grandkids = children_of(kid) == nullptr ? kNoChildren : copy_children_from_octomap(kid, fill, thread);
    block.nodes[i] = Node{log_odds, grandkids};
  }
  return block.index;
}

struct FromOctomapTask {
  const OcNode* from;
  Node* to;     ///< its copy, whose descendants are left to copy
  int subtree;  ///< the root's child above it, whose arena holds its descendants
};

// Copies the root and the levels below it down to the first level that has
// kMinFromOctomapTasks nodes (or the deepest), on thread slot 0, and returns that level's
// nodes, whose subtrees are left to copy.
std::vector<FromOctomapTask> copy_top_from_octomap(const OcNode* root, detail::OctreeStorage& impl,
                                                   std::deque<ArenaFill>& fills) {
  impl.has_root = true;
  impl.root.log_odds = root->getLogOdds();
  std::vector<FromOctomapTask> level, next;
  OcChildren kids = children_of(root);
  const uint8_t mask = octomap_child_mask(kids);
  if (mask == 0) return level;
  Arena& top = impl.arenas[kTopArena];
  impl.root.children = top.allocate_block(mask, 0.0f);
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    const auto* kid = static_cast<const OcNode*>(kids[i]);
    Node& to = top.node(impl.root.children * 8 + i);  // the top arena does not grow again
    to.log_odds = kid->getLogOdds();
    level.push_back({kid, &to, i});
  }
  while (level.size() < kMinFromOctomapTasks && !level.empty()) {
    next.clear();
    for (const FromOctomapTask& task : level) {
      OcChildren task_kids = children_of(task.from);
      const uint8_t task_mask = octomap_child_mask(task_kids);
      if (task_mask == 0) continue;
      const ArenaFill::Block block = fills[task.subtree].allocate(task_mask, 0);
      task.to->children = block.index;
      for (int i = 0; i < 8; ++i) {
        if (!((task_mask >> i) & 1)) continue;
        const auto* kid = static_cast<const OcNode*>(task_kids[i]);
        block.nodes[i].log_odds = kid->getLogOdds();
        next.push_back({kid, &block.nodes[i], task.subtree});
      }
    }
    std::swap(level, next);
  }
  return level;
}

}  // namespace

Octree Octree::from_octomap(const octomap::OcTree& source) {
  LogOddsParams params;
  params.hit = source.getProbHitLog();
  params.miss = source.getProbMissLog();
  params.clamp_min = source.getClampingThresMinLog();
  params.clamp_max = source.getClampingThresMaxLog();
  params.occupied = source.getOccupancyThresLog();
  Octree tree(source.getResolution(), params);
  if (source.getRoot() == nullptr) return tree;
  detail::OctreeStorage& impl = *tree.impl_;
  // The threads share each root subtree's arena, so that the work splits where the tree
  // branches, not by the root's 8 subtrees (the largest holds 27 % of the Ouster map).
  const int threads = tbb::this_task_arena::max_concurrency();
  std::deque<ArenaFill> fills;  // not movable: each holds a lock
  for (int i = 0; i < 8; ++i) fills.emplace_back(impl.arenas[i], threads);
  const std::vector<FromOctomapTask> tasks = copy_top_from_octomap(source.getRoot(), impl, fills);
  tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t t) {
    const int thread = tbb::this_task_arena::current_thread_index();
    tasks[t].to->children = copy_children_from_octomap(tasks[t].from, fills[tasks[t].subtree], thread);
  }, tbb::simple_partitioner());
  for (ArenaFill& fill : fills) fill.finish();
  return tree;
}

std::unique_ptr<octomap::OcTree> Octree::to_octomap() const {
  auto tree = std::make_unique<OcTreeBuilder>(resolution_m_, params_);
  if (!impl_->has_root) return tree;
  OcNode* root = new_octomap_node(impl_->root.log_odds);
  const std::vector<ToOctomapTask> tasks = copy_top_to_octomap(*impl_, root);
  tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t t) {
    copy_children_to_octomap(*tasks[t].arena, *tasks[t].from, tasks[t].to);
  });
  tree->adopt(root, node_count());
  return tree;
}

}  // namespace octoray
