// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mapper.hpp>
#include <octoray/voxel_grid.hpp>

#include "core/backend_table.hpp"
#include "core/clock.hpp"
#include "core/discretize.hpp"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace octoray {

using detail::seconds_since;

struct Mapper::Impl {
  Impl(const detail::BackendEntry& backend_entry, int threads, bool lazy)
      : entry(backend_entry), lazy_eval(lazy), arena(threads > 0 ? threads : tbb::task_arena::automatic) {}

  const detail::BackendEntry& entry;
  const bool lazy_eval;
  Scan discretized;  ///< the scan being inserted, with MapConfig::discretize
  /// Where the merge and the double buffering run: this Mapper's threads only.
  tbb::task_arena arena;
  tbb::task_group merging;  ///< used inside `arena` only
  std::unique_ptr<detail::UpdateStage> stage;
  detail::ScanUpdates computing;  ///< the scan in stages 1-2
  detail::ScanUpdates pending;    ///< computed, waiting for stage 3 (double buffered only)
  bool has_pending = false;
  std::vector<VoxelGrid*> grids;  ///< attached: updated with the tree, scan by scan

  /// Stage 3 of one scan, in the calling thread's arena; returns its seconds.
  double merge(Octree& tree, const detail::ScanUpdates& scan) {
    const auto start = std::chrono::steady_clock::now();
    detail::apply_updates(tree, scan.updates, entry.parallel_merge, lazy_eval);
    for (VoxelGrid* grid : grids)
      for (const detail::VoxelUpdate update : scan.updates) {
        const Key key = key_from_morton(update >> 1);
        if (grid->contains(key)) grid->update(key, (update & 1) != 0);
      }
    return seconds_since(start);
  }
  double merge_pending(Octree& tree) { return merge(tree, pending); }
};

void validate(const MapperOptions& options) {
  if (options.threads < 0)
    throw InvalidConfig("threads", "threads must be 0 (all cores) or more (got " + std::to_string(options.threads) + ")");
  if (options.device_index < -1)
    throw InvalidConfig("device_index", "device_index must be -1 (the best usable) or a device number (got " +
                                            std::to_string(options.device_index) + ")");
}

namespace {

/// OctoMap's setBBXMin/Max: the corners and their keys (validate() checked the range).
detail::BoundingBoxLimit bbx_limit(const BoundingBox& box, double resolution_m) {
  detail::BoundingBoxLimit limit;
  limit.min_m = box.min_m;
  limit.max_m = box.max_m;
  limit.min_key = *detail::point_to_key(box.min_m, 1.0 / resolution_m);
  limit.max_key = *detail::point_to_key(box.max_m, 1.0 / resolution_m);
  return limit;
}

const MapConfig& validated(const MapConfig& config) {
  validate(config);
  return config;
}

std::string describe(const LogOddsParams& p) {
  std::ostringstream text;
  text.precision(9);
  text << "hit " << p.hit << ", miss " << p.miss << ", clamping " << p.clamp_min << " " << p.clamp_max
       << ", occupied at " << p.occupied;
  return text.str();
}

}  // namespace

Mapper::Mapper(const MapConfig& config, const MapperOptions& options)
    : Mapper(config, Octree(validated(config).resolution_m, to_log_odds(config)), options) {}

Mapper::Mapper(const MapConfig& config, Octree initial_tree, const MapperOptions& options)
    : config_(validated(config)), backend_(Backend::automatic), tree_(std::move(initial_tree)) {
  validate(options);
  if (tree_.resolution_m() != config.resolution_m) {
    std::ostringstream text;
    text.precision(17);
    text << "the initial tree's resolution " << tree_.resolution_m() << " m is not the config's " << config.resolution_m
         << " m";
    throw std::invalid_argument(text.str());
  }
  if (!(tree_.params() == to_log_odds(config)))
    throw std::invalid_argument("the initial tree's log-odds (" + describe(tree_.params()) +
                                ") are not the config's (" + describe(to_log_odds(config)) + ")");
  backend_ = resolve_backend(options.backend);
  impl_ = std::make_unique<Impl>(detail::backend_entry(backend_), options.threads, config.lazy_eval);
  detail::TraversalParams traversal = detail::make_traversal_params(config.resolution_m, config.max_range_m);
  if (config.bbx) traversal.bbx = bbx_limit(*config.bbx, config.resolution_m);
  impl_->stage = detail::make_update_stage(backend_, traversal, options.threads, options.device_index);
}

Mapper::~Mapper() = default;

void Mapper::insert(const Scan& scan) {
  Impl& impl = *impl_;
  if (config_.discretize) {
    impl.discretized.origin_world = scan.origin_world;
    detail::discretize_points(scan.points_world, config_.resolution_m, impl.discretized.points_world);
  }
  const Scan& traced = config_.discretize ? impl.discretized : scan;
  const auto start = std::chrono::steady_clock::now();
  if (impl.entry.double_buffered && impl.has_pending) {
    // The previous scan merges on this Mapper's workers while this one is computed.
    double merge_s = 0.0;
    const auto finish_merge = [&] {
      impl.has_pending = false;  // a merge that throws is not tried again
      impl.merging.wait();
      stats_.merge_s += merge_s;
    };
    impl.arena.execute([&] {
      impl.merging.run([&] { merge_s = impl.merge_pending(tree_); });
      try {
        impl.stage->compute(traced, impl.computing);
      } catch (...) {
        finish_merge();  // the tree then holds every scan before this one
        throw;
      }
      stats_.traverse_s += seconds_since(start);
      finish_merge();
    });
  } else {
    impl.stage->compute(traced, impl.computing);
    stats_.traverse_s += seconds_since(start);
  }

  const detail::ScanUpdates& computed = impl.computing;
  stats_.scans += 1;
  stats_.points += scan.points_world.size();
  stats_ += computed.counters;
  stats_.voxel_updates += computed.updates.size();
  stats_.device_traverse_s += computed.device_traverse_s;
  stats_.device_compact_s += computed.device_compact_s;

  if (impl.entry.double_buffered) {
    std::swap(impl.computing, impl.pending);
    impl.has_pending = true;
  } else {
    // Merged from the buffer it was computed in: one scan's updates in memory, not two.
    stats_.merge_s += impl.arena.execute([&] { return impl.merge(tree_, impl.computing); });
  }
}

void Mapper::attach(VoxelGrid& grid) {
  if (grid.resolution_m() != config_.resolution_m || !(grid.params() == tree_.params()))
    throw std::invalid_argument("a voxel grid attached to a Mapper needs the Mapper's resolution and log-odds");
  impl_->grids.push_back(&grid);
}

void Mapper::flush() {
  Impl& impl = *impl_;
  if (!impl.has_pending) return;
  impl.has_pending = false;
  stats_.merge_s += impl.arena.execute([&] { return impl.merge_pending(tree_); });
}

Octree& Mapper::tree() {
  flush();
  return tree_;
}

const Octree& Mapper::tree() const {
  if (impl_->has_pending) throw std::logic_error("Mapper::tree() const: a merge is pending; call flush() first");
  return tree_;
}

}  // namespace octoray
