// SPDX-License-Identifier: BSD-3-Clause
// Stage 3: one scan's sorted unique updates merged into the tree, in parts that walk
// disjoint subtrees (subtree_update.hpp): the root's children, and in parallel their
// subtrees too where one holds many updates, so that threads balance. The nodes above the
// parts ("joints") are pruned or set to the max of their children after the walks, each
// once and children first, as a walk does on leaving a node: the same tree in any order.
#include "core/octree_update.hpp"

#include "core/octree_storage.hpp"
#include "core/shared_blocks.hpp"
#include "core/subtree_update.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <optional>
#include <vector>

namespace octoray::detail {

namespace {

/// Below this a part is not split: its walk is short next to a thread's start, and a
/// split root child's arena gets a whole 2 MiB chunk (SharedBlocks). It also bounds the
/// depth of a split: a node below depth 10 holds at most 8^5 = 32768 leaves. Near the
/// sensor each root child is a chain of one-child nodes down to depth 7-8 (Ouster, 30 m),
/// so the walks start below that.
constexpr std::size_t kMinSplitUpdates = 32768;

/// A walk of update_subtree, or a joint above walks. `node` is the node's index in its
/// arena: the root's block for depth 1, else the arena of root child `root_child`.
struct Piece {
  int joint;  ///< the joint above, -1 below the root
  uint32_t root_child;
  uint32_t node;
  int depth;
  bool is_new = false;
  std::span<const VoxelUpdate> updates;  ///< walks only
  bool dirty = false;
};

struct Plan {
  std::vector<Piece> walks;
  std::vector<Piece> joints;  ///< pre-order: a joint comes before the joints below it
};

Node& node_of(OctreeStorage& impl, const Piece& piece) {
  return impl.arenas[piece.depth == 1 ? kTopArena : piece.root_child].node(piece.node);
}

/// The updates' bits of a depth-`depth` node's child index.
int child_shift(int depth) { return 1 + 3 * (kTreeDepth - 1 - depth); }

/// Sorted updates below a depth-`depth` node, by the child they are below.
struct ChildRanges {
  std::array<std::span<const VoxelUpdate>, 8> of_child{};
  uint8_t used = 0;  ///< the children with updates
};

ChildRanges split_by_child(std::span<const VoxelUpdate> updates, int depth) {
  const int shift = child_shift(depth);
  ChildRanges ranges;
  for (auto begin = updates.begin(); begin != updates.end();) {
    const uint64_t code = *begin >> shift;
    const auto end = std::upper_bound(begin, updates.end(), code,
                                      [&](uint64_t value, VoxelUpdate u) { return value < (u >> shift); });
    const int pos = static_cast<int>(code & 7);
    ranges.of_child[static_cast<std::size_t>(pos)] = {&*begin, static_cast<std::size_t>(end - begin)};
    ranges.used |= uint8_t(1u << pos);
    begin = end;
  }
  return ranges;
}

/// The children block of a node after add_children, and which children it created.
struct AddedChildren {
  uint32_t block;
  uint8_t created;
};

/// Makes the children in `used` exist in `children`, a block of `arena` (kNoChildren for a
/// node without children: a new block). The caller stores the block in its node afterwards:
/// a new block can move the arena's nodes.
AddedChildren add_children(Arena& arena, uint32_t children, uint8_t used) {
  if (children == kNoChildren) return {arena.allocate_block(used, 0.0f), used};  // all new
  const uint8_t created = used & ~arena.masks[children];
  arena.masks[children] |= created;
  for (int pos = 0; pos < 8; ++pos)
    if ((created >> pos) & 1) arena.node(children * 8 + static_cast<uint32_t>(pos)) = Node{};
  return {children, created};
}

/// Makes `piece` a walk, or, when it holds more than `split_updates` updates below an
/// inner or new node, a joint whose children are planned in turn (created when missing).
void plan_piece(OctreeStorage& impl, Piece piece, std::size_t split_updates, Plan& plan) {
  const uint32_t children = node_of(impl, piece).children;
  const bool splits = piece.updates.size() > split_updates && (children != kNoChildren || piece.is_new);
  if (!splits) {
    plan.walks.push_back(piece);
    return;
  }
  const int joint = static_cast<int>(plan.joints.size());
  plan.joints.push_back(Piece{piece.joint, piece.root_child, piece.node, piece.depth, piece.is_new, {}, false});

  const ChildRanges ranges = split_by_child(piece.updates, piece.depth);
  const AddedChildren added = add_children(impl.arenas[piece.root_child], children, ranges.used);
  node_of(impl, piece).children = added.block;
  for (int pos = 0; pos < 8; ++pos) {
    if (!((ranges.used >> pos) & 1)) continue;
    plan_piece(impl,
               Piece{joint, piece.root_child, added.block * 8 + static_cast<uint32_t>(pos), piece.depth + 1,
                     ((added.created >> pos) & 1) != 0, ranges.of_child[static_cast<std::size_t>(pos)], false},
               split_updates, plan);
  }
}

}  // namespace

void apply_updates(Octree& tree, std::span<const VoxelUpdate> sorted_updates, bool parallel, bool lazy_eval) {
  if (sorted_updates.empty()) return;
  OctreeStorage& impl = OctreeAccess::storage(tree);
  const LogOddsParams& params = tree.params();
  const NodeRef root_ref{kRootArena, 0};
  if (!impl.has_root) {
    impl.has_root = true;
    impl.root = Node{};
  } else if (!impl.has_children(root_ref)) {
    // The whole tree is one pruned leaf: it changes only if some update passes its bound.
    const bool any_applies = std::any_of(sorted_updates.begin(), sorted_updates.end(), [&](VoxelUpdate u) {
      return !at_bound(impl.root.log_odds, (u & 1) ? params.hit : params.miss, params);
    });
    if (!any_applies) return;
    impl.expand_node(root_ref);
  }

  const int threads = parallel ? tbb::this_task_arena::max_concurrency() : 1;
  // Four parts a thread or more, so that the largest-first order below evens them out.
  const std::size_t split_updates =
      threads > 1 ? std::max(kMinSplitUpdates, sorted_updates.size() / (4 * static_cast<std::size_t>(threads)))
                  : sorted_updates.size();
  Plan plan;
  // Only a root created just now has no children here.
  const ChildRanges top = split_by_child(sorted_updates, 0);
  const AddedChildren added = add_children(impl.arenas[kTopArena], impl.root.children, top.used);
  impl.root.children = added.block;
  for (int pos = 0; pos < 8; ++pos) {
    if (!((top.used >> pos) & 1)) continue;
    const Piece root_child{-1, static_cast<uint32_t>(pos), added.block * 8 + static_cast<uint32_t>(pos), 1,
                           ((added.created >> pos) & 1) != 0, top.of_child[static_cast<std::size_t>(pos)]};
    plan_piece(impl, root_child, split_updates, plan);
  }

  // A root child's arena is shared where its walks are several, or one that starts below
  // the root child (its top node is in the arena, and must not move while it walks). A
  // walk allocates at most one block per level it descends, so at most 15 an update.
  std::array<std::size_t, 8> arena_new_blocks{};
  std::array<bool, 8> arena_shared{};
  for (const Piece& walk : plan.walks) {
    arena_shared[walk.root_child] |= walk.depth > 1;
    arena_new_blocks[walk.root_child] += walk.updates.size() * static_cast<std::size_t>(kTreeDepth - walk.depth);
  }
  std::array<std::optional<SharedBlocks>, 8> shared;
  for (uint32_t child = 0; child < 8; ++child)
    if (arena_shared[child]) shared[child].emplace(impl.arenas[child], arena_new_blocks[child]);

  // With change detection on, each walk lists its leaves' changes (Morton << 1 | created).
  std::vector<std::vector<uint64_t>> leaf_changes(impl.changes.enabled ? plan.walks.size() : 0);
  auto run = [&](std::size_t i) {
    Piece& walk = plan.walks[i];
    std::vector<uint64_t>* changes = leaf_changes.empty() ? nullptr : &leaf_changes[i];
    if (shared[walk.root_child]) {
      SharedBlocks::Taker blocks(*shared[walk.root_child]);
      Node& top = walk.depth == 1 ? node_of(impl, walk) : blocks.nodes(walk.node >> 3)[walk.node & 7];
      walk.dirty = update_subtree(blocks, params, top, walk.depth, walk.is_new, walk.updates, lazy_eval, changes);
    } else {
      ArenaBlocks blocks{impl.arenas[walk.root_child]};
      walk.dirty = update_subtree(blocks, params, node_of(impl, walk), 1, walk.is_new, walk.updates, lazy_eval, changes);
    }
  };
  if (threads > 1 && plan.walks.size() > 1) {
    // The root's subtrees differ several times in size (the sensor sits at a corner shared
    // by all 8): each thread that comes free takes the largest walk not yet started, so the
    // last to finish are the small ones. Walks are disjoint, so the order is free.
    std::vector<std::size_t> largest_first(plan.walks.size());
    for (std::size_t i = 0; i < plan.walks.size(); ++i) largest_first[i] = i;
    std::sort(largest_first.begin(), largest_first.end(), [&](std::size_t a, std::size_t b) {
      return plan.walks[a].updates.size() > plan.walks[b].updates.size();
    });
    std::atomic<std::size_t> next{0};
    tbb::parallel_for(std::size_t{0}, plan.walks.size(), [&](std::size_t) { run(largest_first[next++]); },
                      tbb::simple_partitioner());
  } else {
    for (std::size_t i = 0; i < plan.walks.size(); ++i) run(i);
  }
  for (auto& blocks : shared)
    if (blocks) blocks->finish();

  // Each key is updated once per scan, so the order in which changes are recorded is free.
  for (const auto& changes : leaf_changes)
    for (uint64_t change : changes) impl.changes.record(change >> 1, change & 1);

  bool changed = false;
  auto mark_above = [&](const Piece& piece) {
    if (!piece.dirty) return;
    if (piece.joint < 0) changed = true;
    else plan.joints[static_cast<std::size_t>(piece.joint)].dirty = true;
  };
  for (const Piece& walk : plan.walks) mark_above(walk);
  for (std::size_t j = plan.joints.size(); j-- > 0;) {
    const Piece& joint = plan.joints[j];
    if (!joint.dirty) continue;
    ArenaBlocks blocks{impl.arenas[joint.root_child]};
    if (!lazy_eval) prune_or_take_max(blocks, node_of(impl, joint));
    mark_above(joint);
  }
  if (changed && !lazy_eval && !impl.prune_node(root_ref)) impl.set_max_of_children(root_ref);
}

}  // namespace octoray::detail
