// SPDX-License-Identifier: BSD-3-Clause
// Not API: one scan's sorted voxel updates applied to an OctoMap tree, as the sequence of
// updateNode calls of insertPointCloud would leave it. Updates arrive in pre-order, so the
// walk is one descent that splits the update list at each node by child; large nodes run
// their children in parallel. Each leaf gets its updates as updateNodeRecurs would (early
// exit at the clamp bound, the tree's own updateNodeLogOdds), each node on a changed path is
// pruned or set to the max of its children once, on the way up (the tree's own
// isNodeCollapsible / pruneNode / updateOccupancyChildren), which ends in the same tree as
// OctoMap's per-update pruning. Nodes are allocated as OctoMap's createNodeChild does, but
// counted per thread and added to tree_size once at the end (createNodeChild's tree_size++
// from several threads would race); pruneNode, which counts itself, runs under a lock.
#pragma once

#include <octoray/detail/octomap_engine.hpp>
#include <octoray/key.hpp>

#include <octomap/OcTreeDataNode.h>
#include <octomap/OcTreeKey.h>

#include <algorithm>
#include <array>
#include <mutex>
#include <span>
#include <vector>

namespace octoray::detail {

/// OctoMap's protected members, named through a derived class as the language allows
/// (a pointer to a member that a derived class makes public).
template <class Tree>
struct OctomapMembers {
  using Node = typename Tree::NodeType;
  struct TreeAccess : Tree {
    using Tree::bbx_max_key;
    using Tree::bbx_min_key;
    using Tree::changed_keys;
    using Tree::root;
    using Tree::size_changed;
    using Tree::tree_max_val;
    using Tree::tree_size;
  };
  struct NodeAccess : Node {
    using Node::children;
  };
  static Node*& root(Tree& t) { return t.*(&TreeAccess::root); }
  static std::size_t& tree_size(Tree& t) { return t.*(&TreeAccess::tree_size); }
  static bool& size_changed(Tree& t) { return t.*(&TreeAccess::size_changed); }
  static octomap::KeyBoolMap& changed_keys(Tree& t) { return t.*(&TreeAccess::changed_keys); }
  static const octomap::OcTreeKey& bbx_min_key(const Tree& t) { return t.*(&TreeAccess::bbx_min_key); }
  static const octomap::OcTreeKey& bbx_max_key(const Tree& t) { return t.*(&TreeAccess::bbx_max_key); }
  static unsigned tree_max_val(const Tree& t) { return t.*(&TreeAccess::tree_max_val); }
  static octomap::AbstractOcTreeNode**& children(Node& n) { return n.*(&NodeAccess::children); }
};

template <class Tree>
class OctomapTreeUpdate {
 public:
  using Node = typename Tree::NodeType;
  using Members = OctomapMembers<Tree>;

  OctomapTreeUpdate(Tree& tree, OctomapEngine& engine, bool lazy_eval)
      : tree_(tree),
        engine_(engine),
        lazy_eval_(lazy_eval),
        detect_changes_(tree.isChangeDetectionEnabled()),
        hit_(tree.getProbHitLog()),
        miss_(tree.getProbMissLog()),
        clamp_min_(tree.getClampingThresMinLog()),
        clamp_max_(tree.getClampingThresMaxLog()) {}

  /// `updates`: sorted by key; several updates of one key apply in their order.
  void apply(std::span<const uint64_t> updates) {
    if (updates.empty()) return;
    logs_.assign(engine_.slot_count(), ThreadLog{});
    engine_.execute([&] {
      ThreadLog& log = logs_[engine_.thread_slot()];
      Node*& root = Members::root(tree_);
      bool root_is_new = false;
      if (root == nullptr) {  // updateNode's search finds nothing: the root is created
        root = new Node();
        ++log.created;
        root_is_new = true;
      }
      visit(root, root_is_new, 0, updates.data(), updates.data() + updates.size(), log);
    });
    std::size_t created = 0;
    for (const ThreadLog& log : logs_) created += log.created;
    Members::tree_size(tree_) += created;
    if (created > 0) Members::size_changed(tree_) = true;
    if (detect_changes_) record_changes();
  }

 private:
  /// Change detection of one leaf, replayed on changed_keys after the parallel part
  /// (each key's entry depends only on that key's own updates).
  struct KeyChange {
    uint64_t morton;
    bool created;        ///< the leaf was created: insert (key, true)
    bool occupancy_flip; ///< an odd number of occupancy changes after that
  };
  struct alignas(64) ThreadLog {
    std::size_t created = 0;
    std::vector<KeyChange> changes;
  };

  float delta(uint64_t update) const { return (update & 1) ? hit_ : miss_; }
  /// updateNode's early exit: the node found is at the bound the update moves towards.
  bool at_bound(float log_odds, float d) const {
    return (d >= 0 && log_odds >= clamp_max_) || (d <= 0 && log_odds <= clamp_min_);
  }

  Node* new_child(Node* parent, unsigned pos, ThreadLog& log) {
    octomap::AbstractOcTreeNode**& children = Members::children(*parent);
    if (children == nullptr) {  // allocNodeChildren
      children = new octomap::AbstractOcTreeNode*[8];
      for (unsigned i = 0; i < 8; ++i) children[i] = nullptr;
    }
    Node* child = new Node();
    children[pos] = static_cast<octomap::AbstractOcTreeNode*>(child);
    ++log.created;
    return child;
  }

  /// expandNode: eight children holding copies of the node's data.
  void expand(Node* node, ThreadLog& log) {
    for (unsigned pos = 0; pos < 8; ++pos) new_child(node, pos, log)->copyData(*node);
  }

  /// Returns whether any update below changed the tree (the node must then be settled).
  bool visit(Node* node, bool is_new, int depth, const uint64_t* first, const uint64_t* last, ThreadLog& log) {
    if (depth == kTreeDepth) return update_leaf(node, is_new, first, last, log);
    if (!is_new && !tree_.nodeHasChildren(node)) {
      // A pruned leaf: OctoMap's search finds it and stops the updates at its bound; the
      // others expand it.
      const float value = node->getLogOdds();
      if (std::all_of(first, last, [&](uint64_t u) { return at_bound(value, delta(u)); })) return false;
      expand(node, log);
    }

    struct Group {
      Node* child;
      bool is_new;
      const uint64_t* first;
      const uint64_t* last;
    };
    std::array<Group, 8> groups;
    std::size_t group_count = 0;
    const int shift = 1 + 3 * (kTreeDepth - 1 - depth);
    for (const uint64_t* u = first; u != last;) {
      const unsigned pos = static_cast<unsigned>((*u >> shift) & 7);
      const uint64_t* end = u + 1;
      while (end != last && static_cast<unsigned>((*end >> shift) & 7) == pos) ++end;
      Group& g = groups[group_count++];
      g.first = u;
      g.last = end;
      if (tree_.nodeChildExists(node, pos)) {
        g.child = tree_.getNodeChild(node, pos);
        g.is_new = false;
      } else {
        g.child = new_child(node, pos, log);
        g.is_new = true;
      }
      u = end;
    }

    std::array<bool, 8> changed{};
    if (group_count > 1 && static_cast<std::size_t>(last - first) >= kParallelUpdates) {
      engine_.parallel_for(group_count, [&](std::size_t i) {
        const Group& g = groups[i];
        changed[i] = visit(g.child, g.is_new, depth + 1, g.first, g.last, logs_[engine_.thread_slot()]);
      });
    } else {
      for (std::size_t i = 0; i < group_count; ++i) {
        const Group& g = groups[i];
        changed[i] = visit(g.child, g.is_new, depth + 1, g.first, g.last, log);
      }
    }
    const bool any_changed = std::any_of(changed.begin(), changed.begin() + group_count, [](bool c) { return c; });
    if (any_changed && !lazy_eval_) settle(node);
    return any_changed;
  }

  /// What updateNodeRecurs does on the way back up: prune, or take the max of the children.
  void settle(Node* node) {
    if (tree_.isNodeCollapsible(node)) {
      std::lock_guard<std::mutex> lock(prune_mutex_);
      if (tree_.pruneNode(node)) return;
    }
    node->updateOccupancyChildren();
  }

  bool update_leaf(Node* leaf, bool is_new, const uint64_t* first, const uint64_t* last, ThreadLog& log) {
    bool changed = false;
    bool flip = false;
    bool fresh = is_new;  // only the first update meets a just-created leaf
    for (const uint64_t* u = first; u != last; ++u) {
      const float d = delta(*u);
      if (!fresh && at_bound(leaf->getLogOdds(), d)) continue;
      const bool occupied_before = tree_.isNodeOccupied(leaf);
      tree_.updateNodeLogOdds(leaf, d);
      if (!fresh && occupied_before != tree_.isNodeOccupied(leaf)) flip = !flip;
      fresh = false;
      changed = true;
    }
    if (detect_changes_ && (is_new || flip)) log.changes.push_back(KeyChange{*first >> 1, is_new, flip});
    return changed;
  }

  /// OctoMap's leaf-level rule, key by key: a created leaf inserts (key, true); an
  /// occupancy change inserts (key, false), or erases an entry that is false.
  void record_changes() {
    octomap::KeyBoolMap& changed_keys = Members::changed_keys(tree_);
    for (const ThreadLog& log : logs_) {
      for (const KeyChange& change : log.changes) {
        const Key k = key_from_morton(change.morton);
        const octomap::OcTreeKey key(k.x, k.y, k.z);
        if (change.created) changed_keys.insert(std::pair<octomap::OcTreeKey, bool>(key, true));
        if (!change.occupancy_flip) continue;
        const auto it = changed_keys.find(key);
        if (it == changed_keys.end())
          changed_keys.insert(std::pair<octomap::OcTreeKey, bool>(key, false));
        else if (!it->second)
          changed_keys.erase(it);
      }
    }
  }

  /// Below this many updates a node's children are updated by one thread.
  static constexpr std::size_t kParallelUpdates = 4096;

  Tree& tree_;
  OctomapEngine& engine_;
  const bool lazy_eval_;
  const bool detect_changes_;
  const float hit_, miss_, clamp_min_, clamp_max_;
  std::vector<ThreadLog> logs_;
  std::mutex prune_mutex_;
};

}  // namespace octoray::detail
