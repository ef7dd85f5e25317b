// SPDX-License-Identifier: BSD-3-Clause
// OcTree::castRay step for step (its own DDA, which differs from computeRayKeys in the
// half-voxel offset), with each voxel looked up from the deepest node it shares with the
// previous voxel instead of from the root; and batches of rays in parallel, which a large
// batch casts on a ClassGrid built for it, or on a device (the backend table's GridCaster)
// that the grid is copied to.
#include "core/backend_table.hpp"
#include "core/cast_lanes.hpp"
#include "core/cast_walk.hpp"

#include <octoray/config.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <optional>
#include <string>

namespace octoray {

namespace {

using detail::CastWalk;
using detail::ClassGrid;
using detail::PathSearch;

/// Runs a started walk to its end, one lookup at a time.
void finish_walk(CastWalk& walk, PathSearch& search) {
  while (walk.step(search)) {
    PathSearch::Found found;
    while ((found = search.descend()) == PathSearch::Found::pending) {
    }
    if (!walk.visit(found, search.log_odds())) return;
  }
}

/// Casts rays [begin, end) with kLanes walks interleaved: while one lane waits on memory
/// for its lookup, the others go on, so many lookups are in flight at once.
void cast_interleaved(const Octree& tree, std::span<const Ray> rays, std::size_t begin, std::size_t end,
                      bool ignore_unknown, double max_range_m, std::vector<RayHit>& hits) {
  constexpr int kLanes = 12;
  const detail::OctreeStorage& impl = detail::OctreeAccess::storage(tree);
  struct Lane {
    PathSearch search;
    CastWalk walk;
    std::size_t ray = 0;
    bool active = false;
  };
  std::array<std::optional<Lane>, kLanes> lanes;
  std::size_t next = begin;
  // Gives a lane rays until one needs a lookup (rays answered at their origin finish here).
  const auto launch = [&](Lane& lane) {
    lane.active = false;
    while (next < end) {
      const std::size_t i = next++;
      if (lane.walk.start(tree.resolution_m(), tree.params().occupied, rays[i].origin_m, rays[i].direction,
                          ignore_unknown, max_range_m, lane.search) &&
          lane.walk.step(lane.search)) {
        lane.ray = i;
        lane.active = true;
        return;
      }
      hits[i] = lane.walk.result();
    }
  };
  int active = 0;
  for (auto& lane : lanes) {
    lane.emplace(Lane{PathSearch(impl), CastWalk{}, 0, false});
    launch(*lane);
    active += lane->active;
  }
  while (active > 0) {
    for (auto& slot : lanes) {
      Lane& lane = *slot;
      if (!lane.active) continue;
      const PathSearch::Found found = lane.search.descend();
      if (found == PathSearch::Found::pending) continue;
      if (lane.walk.visit(found, lane.search.log_odds()) && lane.walk.step(lane.search)) continue;
      hits[lane.ray] = lane.walk.result();
      launch(lane);
      active -= !lane.active;
    }
  }
}

/// The grid for a batch of `ray_count` rays, when building it is cheaper than the tree
/// lookups it saves: it costs about as much as a walk over the tree's nodes, and
/// a cast ray looks up tens to hundreds of voxels. A tree whose nodes are spread far
/// apart would need a grid much larger than itself and gets none.
std::optional<ClassGrid> grid_of(const Octree& tree) {
  return ClassGrid::build(detail::OctreeAccess::storage(tree), tree.params().occupied, 2 * tree.node_count() + 4096);
}

std::optional<ClassGrid> grid_for_batch(const Octree& tree, std::size_t ray_count) {
  constexpr std::size_t kNodesPerRay = 16;
  if (ray_count * kNodesPerRay < tree.node_count()) return std::nullopt;
  return grid_of(tree);
}

}  // namespace

RayHit Octree::cast_ray(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& direction, bool ignore_unknown,
                        double max_range_m) const {
  PathSearch search(*impl_);
  CastWalk walk;
  if (walk.start(resolution_m_, params_.occupied, origin_m, direction, ignore_unknown, max_range_m, search))
    finish_walk(walk, search);
  return walk.result();
}

struct RayCaster::Impl {
  Impl(Backend resolved, int thread_count, std::unique_ptr<detail::GridCaster> device_caster)
      : backend(resolved),
        threads(thread_count > 0 ? thread_count : tbb::this_task_arena::max_concurrency()),
        arena(threads),
        device(std::move(device_caster)) {}

  /// Casts on the device, when there is one and the tree has a grid; false: the caller
  /// casts on the CPU.
  bool cast_on_device(const Octree& tree, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                      std::vector<RayHit>& hits) {
    if (!device) return false;
    if (&tree == unchanged_tree) {
      if (!unchanged_grid) unchanged_grid = grid_of(tree);
      if (!*unchanged_grid) return false;
      if (!device_holds_unchanged_grid) device->load(**unchanged_grid);
      device_holds_unchanged_grid = true;
    } else {
      const std::optional<ClassGrid> batch_grid = grid_of(tree);
      if (!batch_grid) return false;
      device->load(*batch_grid);
      device_holds_unchanged_grid = false;
    }
    device->cast(tree.resolution_m(), rays, ignore_unknown, max_range_m, hits);
    return true;
  }

  Backend backend;
  int threads;
  tbb::task_arena arena;
  std::unique_ptr<detail::GridCaster> device;  ///< null: casts on the arena
  const Octree* unchanged_tree = nullptr;  ///< assume_unchanged()'s, whose grid is kept
  std::optional<std::optional<ClassGrid>> unchanged_grid;  ///< built at its first batch (may be none)
  bool device_holds_unchanged_grid = false;
};

RayCaster::RayCaster(int threads) : RayCaster(RayCasterOptions{Backend::tbb, std::max(threads, 0), -1}) {}

RayCaster::RayCaster(const RayCasterOptions& options) {
  if (options.threads < 0)
    throw InvalidConfig("threads", "threads must be 0 (all cores) or more (got " + std::to_string(options.threads) + ")");
  if (options.device_index < -1)
    throw InvalidConfig("device_index", "device_index must be -1 (the best usable) or a device number (got " +
                                            std::to_string(options.device_index) + ")");
  const Backend backend = resolve_backend(options.backend);
  const int threads = backend == Backend::serial ? 1 : options.threads;
  impl_ = std::make_unique<Impl>(backend, threads, detail::make_grid_caster(backend, options.device_index));
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;
int RayCaster::threads() const { return impl_->threads; }
Backend RayCaster::backend() const { return impl_->backend; }

void RayCaster::assume_unchanged(const Octree& tree) {
  impl_->unchanged_tree = &tree;
  impl_->unchanged_grid.reset();
  impl_->device_holds_unchanged_grid = false;
}

void RayCaster::cast(const Octree& tree, std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                     std::vector<RayHit>& hits) {
  hits.resize(rays.size());
  if (impl_->cast_on_device(tree, rays, ignore_unknown, max_range_m, hits)) return;
  impl_->arena.execute([&] {
    std::optional<ClassGrid> batch_grid;
    const ClassGrid* grid = nullptr;
    if (&tree == impl_->unchanged_tree) {
      if (!impl_->unchanged_grid) impl_->unchanged_grid = grid_of(tree);
      if (*impl_->unchanged_grid) grid = &**impl_->unchanged_grid;
    } else if ((batch_grid = grid_for_batch(tree, rays.size()))) {
      grid = &*batch_grid;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      if (grid) {
        detail::cast_on_grid(*grid, {tree.resolution_m(), tree.params().occupied, ignore_unknown, max_range_m}, rays,
                             r.begin(), r.end(), hits);
      } else {
        cast_interleaved(tree, rays, r.begin(), r.end(), ignore_unknown, max_range_m, hits);
      }
    });
  });
}

std::vector<RayHit> Octree::cast_rays(std::span<const Ray> rays, bool ignore_unknown, double max_range_m,
                                      int threads) const {
  std::vector<RayHit> hits;
  RayCaster(threads).cast(*this, rays, ignore_unknown, max_range_m, hits);
  return hits;
}

}  // namespace octoray
