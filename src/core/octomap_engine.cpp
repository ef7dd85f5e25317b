// SPDX-License-Identifier: BSD-3-Clause
// The compiled half of OctomapBackend: a scan's updates from octoray's stages, with the
// scan prepared as OctoMap's insert calls prepare it (frame transform, discretize, a
// sensor origin that is not a number), and the task arena the tree update runs in.
#include <octoray/detail/octomap_engine.hpp>
#include <octoray/octomap_backend.hpp>

#include "core/backend_table.hpp"
#include "core/discretize.hpp"
#include "core/ray_keys.hpp"

#include <octoray/config.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <optional>

namespace octoray {

void validate(const OctomapBackendOptions& options) {
  if (options.threads < 0)
    throw InvalidConfig("threads", "threads must be 0 (all cores) or more (got " + std::to_string(options.threads) + ")");
  if (options.device_index < -1)
    throw InvalidConfig("device_index", "device_index must be -1 (the best usable) or a device number (got " +
                                            std::to_string(options.device_index) + ")");
}

OctomapBackend::OctomapBackend(const OctomapBackendOptions& options) {
  validate(options);
  engine_ = std::make_unique<detail::OctomapEngine>(options.backend, options.threads, options.device_index);
}

namespace detail {

namespace {

bool same_traversal(const TraversalParams& a, const TraversalParams& b) {
  if (a.resolution_m != b.resolution_m || a.max_range_m != b.max_range_m || a.bbx.has_value() != b.bbx.has_value())
    return false;
  if (!a.bbx) return true;
  return a.bbx->min_m == b.bbx->min_m && a.bbx->max_m == b.bbx->max_m && a.bbx->min_key == b.bbx->min_key &&
         a.bbx->max_key == b.bbx->max_key;
}

TraversalParams traversal_of(const OctomapScanRequest& r) {
  TraversalParams params = make_traversal_params(r.resolution_m, r.max_range_m);
  if (r.use_bbx) {
    BoundingBoxLimit bbx;
    bbx.min_m = Eigen::Vector3f(r.bbx_min_m[0], r.bbx_min_m[1], r.bbx_min_m[2]);
    bbx.max_m = Eigen::Vector3f(r.bbx_max_m[0], r.bbx_max_m[1], r.bbx_max_m[2]);
    bbx.min_key = Key{r.bbx_min_key[0], r.bbx_min_key[1], r.bbx_min_key[2]};
    bbx.max_key = Key{r.bbx_max_key[0], r.bbx_max_key[1], r.bbx_max_key[2]};
    params.bbx = bbx;
  }
  return params;
}

Eigen::Vector3f to_eigen(const octomap::point3d& p) { return Eigen::Vector3f(p.x(), p.y(), p.z()); }

}  // namespace

struct OctomapEngine::Impl {
  Impl(Backend requested, int threads_, int device)
      : backend(resolve_backend(requested)),
        threads(threads_),
        device_index(device),
        arena(threads_ > 0 ? threads_ : tbb::task_arena::automatic) {
    const std::string why = backend_unavailable_reason(backend);
    if (!why.empty()) throw std::runtime_error("backend '" + std::string(to_string(backend)) + "' is not available: " + why);
  }

  UpdateStage& stage_for(const TraversalParams& params) {
    if (!stage || !same_traversal(params, stage_params)) {
      stage = make_update_stage(backend, params, threads, device_index);
      stage_params = params;
    }
    return *stage;
  }

  /// The cloud as OctoMap's insert sees it: moved by `frame` (Pointcloud::transform, point
  /// by point) or copied.
  void load_points(const octomap::Pointcloud& cloud, const octomath::Pose6D* frame) {
    auto& points = scan.points_world;
    points.resize(cloud.size());
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), 8192), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i)
          points[i] = to_eigen(frame != nullptr ? frame->transform(cloud[i]) : cloud[i]);
      });
    });
  }

  /// computeUpdate from an origin that is not a number: every ray is dropped, but with
  /// unlimited range each end point in the key range (and the box) is still occupied.
  void occupied_only(const TraversalParams& params) {
    out.clear();
    if (params.max_range_m >= 0.0) return;
    for (const Eigen::Vector3f& p : scan.points_world) {
      if (params.bbx && !params.bbx->contains(p)) continue;
      if (const auto key = point_to_key(p, params.inverse_resolution)) out.updates.push_back(make_update(*key, true));
    }
    std::sort(out.updates.begin(), out.updates.end());
    out.updates.erase(std::unique(out.updates.begin(), out.updates.end()), out.updates.end());
  }

  Backend backend;
  int threads;
  int device_index;
  tbb::task_arena arena;
  std::unique_ptr<UpdateStage> stage;
  TraversalParams stage_params;
  Scan scan;
  std::vector<Eigen::Vector3f> discretized;
  ScanUpdates out;
  std::vector<std::pair<uint64_t, uint64_t>> ray_records;  ///< (update, order of application)
  std::vector<uint64_t> ray_out;
};

OctomapEngine::OctomapEngine(Backend backend, int threads, int device_index)
    : impl_(std::make_unique<Impl>(backend, threads, device_index)) {}

OctomapEngine::~OctomapEngine() = default;

Backend OctomapEngine::backend() const { return impl_->backend; }

std::span<const uint64_t> OctomapEngine::scan_updates(const octomap::Pointcloud& cloud,
                                                      const octomap::point3d& sensor_origin,
                                                      const octomath::Pose6D* frame,
                                                      const OctomapScanRequest& request) {
  Impl& impl = *impl_;
  const TraversalParams params = traversal_of(request);
  UpdateStage& stage = impl.stage_for(params);  // refuses a limit the backend cannot apply
  impl.load_points(cloud, frame);
  impl.scan.origin_world = to_eigen(frame != nullptr ? frame->transform(sensor_origin) : sensor_origin);
  if (request.discretize) {
    discretize_points(impl.scan.points_world, request.resolution_m, impl.discretized);
    std::swap(impl.scan.points_world, impl.discretized);
  }
  if (is_finite(impl.scan.origin_world)) {
    stage.compute(impl.scan, impl.out);
  } else {
    impl.occupied_only(params);
  }
  return impl.out.updates;
}

std::span<const uint64_t> OctomapEngine::ray_updates(const octomap::Pointcloud& cloud, const octomap::point3d& origin,
                                                     double resolution_m) {
  Impl& impl = *impl_;
  impl.load_points(cloud, nullptr);
  const Eigen::Vector3f from = to_eigen(origin);
  const TraversalParams params = make_traversal_params(resolution_m, -1.0);
  const auto& points = impl.scan.points_world;
  auto& records = impl.ray_records;
  records.clear();
  impl.arena.execute([&] {
    // Each run of points lists its updates; the order of application is (point, step).
    constexpr std::size_t kRun = 1024;
    const std::size_t runs = (points.size() + kRun - 1) / kRun;
    std::vector<std::vector<std::pair<uint64_t, uint64_t>>> per_run(runs);
    tbb::parallel_for(std::size_t{0}, runs, [&](std::size_t r) {
      auto& list = per_run[r];
      for (std::size_t i = r * kRun; i < std::min(points.size(), (r + 1) * kRun); ++i) {
        uint64_t step = 0;
        const uint64_t order = static_cast<uint64_t>(i) << 24;  // a ray has fewer than 2^24 keys
        const bool traced = compute_ray_keys(from, points[i], params, [&](const Key& key) {
          list.emplace_back(make_update(key, false), order | step++);
        });
        if (traced) {
          if (const auto key = point_to_key(points[i], params.inverse_resolution))
            list.emplace_back(make_update(*key, true), order | step);
        }
      }
    });
    std::size_t total = 0;
    for (const auto& list : per_run) total += list.size();
    records.reserve(total);
    for (const auto& list : per_run) records.insert(records.end(), list.begin(), list.end());
    tbb::parallel_sort(records.begin(), records.end(), [](const auto& a, const auto& b) {
      return (a.first >> 1) != (b.first >> 1) ? (a.first >> 1) < (b.first >> 1) : a.second < b.second;
    });
  });
  impl.ray_out.resize(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) impl.ray_out[i] = records[i].first;
  return impl.ray_out;
}

void OctomapEngine::execute(const std::function<void()>& work) { impl_->arena.execute(work); }

void OctomapEngine::parallel_for(std::size_t count, const std::function<void(std::size_t)>& task) {
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) { task(i); });
}

std::size_t OctomapEngine::thread_slot() const {
  const int slot = tbb::this_task_arena::current_thread_index();
  return slot < 0 ? 0 : static_cast<std::size_t>(slot);
}

std::size_t OctomapEngine::slot_count() const { return static_cast<std::size_t>(impl_->arena.max_concurrency()); }

}  // namespace detail
}  // namespace octoray
