// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/backend.hpp>
#include <octoray/config.hpp>
#include <octoray/octree.hpp>
#include <octoray/scan.hpp>

#include <cstdint>
#include <memory>

namespace octoray {

/// @brief Counters and stage times accumulated over every inserted scan.
struct InsertStats {
  uint64_t scans = 0;
  uint64_t points = 0;           ///< points handed to insert()
  uint64_t non_finite_points = 0;  ///< NaN/Inf points, skipped
  uint64_t rays = 0;             ///< rays traversed (finite points)
  uint64_t ray_steps = 0;        ///< free keys emitted by the traversal, duplicates included
  uint64_t dropped_rays = 0;     ///< rays whose origin or end lies outside the key range
  uint64_t voxel_updates = 0;    ///< unique (voxel, scan) updates applied to the tree
  double traverse_s = 0.0;       ///< stage 1 + 2: traversal and dedup
  double merge_s = 0.0;          ///< stage 3: octree update and prune
  double device_traverse_s = 0.0;  ///< vulkan: GPU time of traversal (timestamp queries)
  double device_compact_s = 0.0;   ///< vulkan: GPU time of hash-table compaction
};

/// @brief Options of a Mapper beyond the map parameters.
struct MapperOptions {
  Backend backend = Backend::automatic;
  int threads = 0;  ///< 0: all cores (TBB's default)
  int device_index = -1;  ///< Vulkan device (see list_compute_devices()); -1: the best usable
};

/// @brief Inserts scans into an Octree exactly as octomap::OcTree::insertPointCloud(
/// cloud, origin, max_range, lazy_eval = false, discretize = false) would.
class Mapper {
 public:
  /// @throws std::runtime_error when the backend is not available, saying why.
  explicit Mapper(const MapConfig& config, const MapperOptions& options = {});
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  /// @brief Runs stages 1-2 of `scan`. With the Vulkan backend the CPU merges the previous
  /// scan into the tree meanwhile (double buffering); scans still merge in order, so the
  /// tree is the same. `scan` is not needed after the call returns.
  void insert(const Scan& scan);

  /// @brief The tree, every inserted scan merged (a pending merge finishes first).
  const Octree& tree() const;
  Octree& tree();
  const MapConfig& config() const { return config_; }
  /// @brief Counters of every inserted scan; a pending merge adds its time to `merge_s`
  /// when it finishes (at the next insert() or tree()).
  const InsertStats& stats() const { return stats_; }
  /// @brief The backend actually in use (never `automatic`).
  Backend backend() const { return backend_; }

 private:
  /// Merges the scan whose updates wait in the second buffer, if any.
  void finish_pending_merge() const;

  struct Impl;
  MapConfig config_;
  Backend backend_;
  // Mutable: reading the tree or the stats finishes a pending merge first.
  mutable Octree tree_;
  mutable InsertStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoray
