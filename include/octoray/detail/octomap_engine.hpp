// SPDX-License-Identifier: BSD-3-Clause
// Not API: the compiled half of OctomapBackend, called by its templates. It computes a
// scan's voxel updates with octoray's stages and runs the tree update's tasks in its own
// TBB task arena.
#pragma once

#include <octoray/backend.hpp>

#include <octomap/Pointcloud.h>
#include <octomap/octomap_types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>

namespace octoray::detail {

/// The tree's settings that shape a scan's updates, read from the tree by the templates.
struct OctomapScanRequest {
  double resolution_m = 0.1;
  double max_range_m = -1.0;
  bool discretize = false;
  bool use_bbx = false;  ///< the tree's useBBXLimit
  std::array<float, 3> bbx_min_m{}, bbx_max_m{};
  std::array<uint16_t, 3> bbx_min_key{}, bbx_max_key{};  ///< the tree's own bbx keys
};

class OctomapEngine {
 public:
  OctomapEngine(Backend backend, int threads, int device_index);
  ~OctomapEngine();
  OctomapEngine(const OctomapEngine&) = delete;
  OctomapEngine& operator=(const OctomapEngine&) = delete;

  Backend backend() const;

  /// What computeUpdate (computeDiscreteUpdate with `discretize`) yields for the cloud,
  /// first moved by `frame` when given: sorted unique updates, Morton code << 1 | hit.
  /// Valid until the next call.
  std::span<const uint64_t> scan_updates(const octomap::Pointcloud& cloud, const octomap::point3d& sensor_origin,
                                         const octomath::Pose6D* frame, const OctomapScanRequest& request);
  /// insertPointCloudRays' updates: per ray its free keys then its end point, sorted by key
  /// with the updates of one key kept in the order insertPointCloudRays applies them.
  std::span<const uint64_t> ray_updates(const octomap::Pointcloud& cloud, const octomap::point3d& origin,
                                        double resolution_m);

  /// Runs `work` in this engine's task arena.
  void execute(const std::function<void()>& work);
  /// Runs task(0..count-1) in parallel; call from inside execute().
  void parallel_for(std::size_t count, const std::function<void(std::size_t)>& task);
  /// Index of the calling worker in the arena, below slot_count().
  std::size_t thread_slot() const;
  std::size_t slot_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoray::detail
