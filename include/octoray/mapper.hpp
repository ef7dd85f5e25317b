// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <octoray/backend.hpp>
#include <octoray/config.hpp>
#include <octoray/octree.hpp>
#include <octoray/scan.hpp>
#include <octoray/stats.hpp>

#include <memory>

namespace octoray {

class VoxelGrid;

/// @brief Options of a Mapper beyond the map parameters.
struct MapperOptions {
  Backend backend = Backend::automatic;
  int threads = 0;  ///< worker threads of this Mapper (its own TBB task arena); 0: all cores
  int device_index = -1;  ///< Vulkan device (see list_compute_devices()); -1: the best usable
};

/// @brief Checks that threads >= 0 and device_index >= -1.
/// @throws InvalidConfig saying which value and why.
void validate(const MapperOptions& options);

/// @brief Inserts scans into an Octree exactly as octomap::OcTree::insertPointCloud(
/// cloud, origin, max_range, lazy_eval, discretize) would, with MapConfig's bbx,
/// discretize and lazy_eval as OctoMap's bounding-box limit and insert arguments.
///
/// All its parallel work runs in its own TBB task arena of `MapperOptions::threads`
/// threads, so Mappers of different thread counts can run side by side in one program
/// (each called from one thread at a time).
class Mapper {
 public:
  /// @brief A Mapper with an empty tree.
  /// @throws InvalidConfig for a bad config or options, or a bounding box on a backend
  /// that cannot apply it (vulkan); std::runtime_error when the backend is not available,
  /// saying why.
  explicit Mapper(const MapConfig& config, const MapperOptions& options = {});
  /// @brief A Mapper that goes on inserting into `initial_tree` (e.g. a checkpoint).
  /// @throws std::invalid_argument when the tree's resolution or log-odds parameters are
  /// not those of `config`; else as the constructor above.
  Mapper(const MapConfig& config, Octree initial_tree, const MapperOptions& options = {});
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  /// @brief Runs stages 1-2 of `scan`. On a double-buffered backend (vulkan) the CPU
  /// merges the previous scan into the tree meanwhile, and this scan's merge waits for the
  /// next insert() or flush(); scans still merge in order, so the tree is the same.
  /// `scan` is not needed after the call returns.
  void insert(const Scan& scan);
  /// @brief Finishes a pending merge: afterwards the tree holds every inserted scan.
  void flush();

  /// @brief Also applies each scan's updates, as they merge into the tree, to the voxels
  /// of `grid` inside its box (VoxelGrid::update), so the grid's voxels equal the tree's
  /// finest values there, at no second ray traversal. The grid must outlive the Mapper.
  /// @throws std::invalid_argument when the grid's resolution or log-odds are not the
  /// Mapper's.
  void attach(VoxelGrid& grid);

  /// @brief The tree with every inserted scan merged (flushes first).
  Octree& tree();
  /// @brief The tree with every inserted scan merged.
  /// @throws std::logic_error while a merge is pending (call flush() first).
  const Octree& tree() const;
  const MapConfig& config() const { return config_; }
  /// @brief Counters of every inserted scan; a pending merge adds its time to `merge_s`
  /// when it finishes.
  const InsertStats& stats() const { return stats_; }
  /// @brief The backend actually in use (never `automatic`).
  Backend backend() const { return backend_; }

 private:
  struct Impl;
  MapConfig config_;
  Backend backend_;
  Octree tree_;
  InsertStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoray
