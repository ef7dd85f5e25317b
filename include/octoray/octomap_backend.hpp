// SPDX-License-Identifier: BSD-3-Clause
// octoray as the insert of an existing OctoMap program: the caller's octomap::OcTree,
// ColorOcTree or OcTreeStamped is updated in place, as its own insertPointCloud would.
#pragma once

#include <octoray/backend.hpp>
#include <octoray/detail/octomap_engine.hpp>
#include <octoray/detail/octomap_tree_update.hpp>

#include <octomap/ColorOcTree.h>
#include <octomap/Pointcloud.h>
#include <octomap/octomap_types.h>

#include <memory>
#include <stdexcept>
#include <type_traits>

namespace octoray {

/// @brief Options of an OctomapBackend.
struct OctomapBackendOptions {
  Backend backend = Backend::automatic;
  int threads = 0;        ///< worker threads (its own TBB task arena); 0: all cores
  int device_index = -1;  ///< Vulkan device (see list_compute_devices()); -1: the best usable
};

/// @brief Does what an OctoMap tree's own insert calls do, into that tree, with octoray's
/// ray traversal and a parallel tree update. The tree's resolution, probabilities,
/// clamping, bounding-box limit and change detection are read from the tree at each call;
/// afterwards the tree equals (operator==, .ot bytes, size(), changed keys) what the same
/// OctoMap call gives. `Tree` is octomap::OcTree, ColorOcTree, OcTreeStamped, or another
/// OccupancyOcTreeBase of 16 levels. A ColorOcTree is updated with lazy_eval = true only:
/// the colour its pruneNode averages depends on the order of OctoMap's per-voxel updates
/// (docs/compatibility.md). One object holds the worker threads and buffers: keep
/// it for many calls, from one thread at a time.
class OctomapBackend {
 public:
  /// @throws InvalidConfig for bad options; std::runtime_error when the backend is not
  /// available here, saying why.
  explicit OctomapBackend(const OctomapBackendOptions& options = {});

  /// @brief The backend actually in use (never `automatic`).
  Backend backend() const { return engine_->backend(); }

  /// @brief As `tree.insertPointCloud(scan, sensor_origin, maxrange, lazy_eval, discretize)`.
  /// @throws std::invalid_argument for a tree of another depth, a ColorOcTree without
  /// lazy_eval, or a bounding-box limit on a backend that cannot apply it (vulkan).
  template <class Tree>
  void insert_point_cloud(Tree& tree, const octomap::Pointcloud& scan, const octomap::point3d& sensor_origin,
                          double maxrange = -1.0, bool lazy_eval = false, bool discretize = false) {
    check_lazy<Tree>(lazy_eval);
    apply(tree, engine_->scan_updates(scan, sensor_origin, nullptr, request(tree, maxrange, discretize)), lazy_eval);
  }

  /// @brief As `tree.insertPointCloud(scan, sensor_origin, frame_origin, maxrange, lazy_eval,
  /// discretize)`: the scan and the sensor origin are first moved by `frame_origin`.
  template <class Tree>
  void insert_point_cloud(Tree& tree, const octomap::Pointcloud& scan, const octomap::point3d& sensor_origin,
                          const octomap::pose6d& frame_origin, double maxrange = -1.0, bool lazy_eval = false,
                          bool discretize = false) {
    check_lazy<Tree>(lazy_eval);
    apply(tree, engine_->scan_updates(scan, sensor_origin, &frame_origin, request(tree, maxrange, discretize)),
          lazy_eval);
  }

  /// @brief As `tree.insertPointCloudRays(scan, origin, maxrange, lazy_eval)`: every ray
  /// updates its voxels one by one, without the per-scan dedup (OctoMap ignores `maxrange`
  /// and the bounding-box limit here, and so does this).
  template <class Tree>
  void insert_point_cloud_rays(Tree& tree, const octomap::Pointcloud& scan, const octomap::point3d& origin,
                               double /*maxrange*/ = -1.0, bool lazy_eval = false) {
    check_depth(tree);
    check_lazy<Tree>(lazy_eval);
    if (scan.size() < 1) return;
    apply(tree, engine_->ray_updates(scan, origin, tree.getResolution()), lazy_eval);
  }

 private:
  template <class Tree>
  static void check_depth(const Tree& tree) {
    if (tree.getTreeDepth() != kTreeDepth || detail::OctomapMembers<Tree>::tree_max_val(tree) != kTreeMaxVal)
      throw std::invalid_argument("OctomapBackend: only trees of 16 levels (tree_max_val 32768) are supported");
  }

  template <class Tree>
  static detail::OctomapScanRequest request(const Tree& tree, double maxrange, bool discretize) {
    check_depth(tree);
    detail::OctomapScanRequest r;
    r.resolution_m = tree.getResolution();
    r.max_range_m = maxrange;
    r.discretize = discretize;
    r.use_bbx = tree.bbxSet();
    if (r.use_bbx) {
      const octomap::point3d min = tree.getBBXMin(), max = tree.getBBXMax();
      const octomap::OcTreeKey& min_key = detail::OctomapMembers<Tree>::bbx_min_key(tree);
      const octomap::OcTreeKey& max_key = detail::OctomapMembers<Tree>::bbx_max_key(tree);
      for (int i = 0; i < 3; ++i) {
        r.bbx_min_m[i] = min(i);
        r.bbx_max_m[i] = max(i);
        r.bbx_min_key[i] = min_key[i];
        r.bbx_max_key[i] = max_key[i];
      }
    }
    return r;
  }

  template <class Tree>
  static void check_lazy(bool lazy_eval) {
    if (std::is_base_of_v<octomap::ColorOcTreeNode, typename Tree::NodeType> && !lazy_eval)
      throw std::invalid_argument(
          "OctomapBackend: a ColorOcTree needs lazy_eval = true (then updateInnerOccupancy() and prune()): the "
          "colours its pruning averages depend on the order of OctoMap's updates, which the parallel update does "
          "not follow");
  }

  template <class Tree>
  void apply(Tree& tree, std::span<const uint64_t> updates, bool lazy_eval) {
    detail::OctomapTreeUpdate<Tree>(tree, *engine_, lazy_eval).apply(updates);
  }

  std::unique_ptr<detail::OctomapEngine> engine_;
};

/// @brief Checks that threads >= 0 and device_index >= -1.
/// @throws InvalidConfig saying which value and why.
void validate(const OctomapBackendOptions& options);

}  // namespace octoray
