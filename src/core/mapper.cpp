// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mapper.hpp>

#include "core/update_stage.hpp"

#include <tbb/global_control.h>

#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

namespace octoray {

struct Mapper::Impl {
  std::unique_ptr<tbb::global_control> thread_limit;
  std::unique_ptr<detail::UpdateStage> stage;
  detail::ScanUpdates computing;  ///< the scan in stages 1-2
  detail::ScanUpdates pending;    ///< computed, waiting for stage 3
  bool has_pending = false;
  bool parallel_merge = true;
  /// The device computes while the CPU merges; the CPU stages would only compete for cores.
  bool double_buffered = false;
};

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<detail::UpdateStage> make_stage(Backend backend, const detail::TraversalParams& params,
                                                int device_index) {
  switch (backend) {
    case Backend::serial: return detail::make_serial_stage(params);
    case Backend::tbb: return detail::make_tbb_stage(params);
    case Backend::vulkan:
#ifdef OCTORAY_HAVE_VULKAN
      return detail::make_vulkan_stage(params, device_index);
#endif
    case Backend::automatic: break;
  }
  (void)device_index;
  throw std::logic_error("no update stage for backend '" + std::string(to_string(backend)) + "'");
}
}  // namespace

Mapper::Mapper(const MapConfig& config, const MapperOptions& options)
    : config_(config),
      backend_(resolve_backend(options.backend)),
      tree_(config.resolution_m, to_log_odds(config)),
      impl_(std::make_unique<Impl>()) {
  if (const std::string why = backend_unavailable_reason(backend_); !why.empty())
    throw std::runtime_error("backend '" + std::string(to_string(backend_)) + "' is not available: " + why);
  if (options.threads > 0)
    impl_->thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(options.threads));
  const auto params = detail::make_traversal_params(config.resolution_m, config.max_range_m);
  // The serial backend is the specification: nothing of it runs in parallel.
  impl_->parallel_merge = backend_ != Backend::serial;
  impl_->double_buffered = backend_ == Backend::vulkan;
  impl_->stage = make_stage(backend_, params, options.device_index);
}

Mapper::~Mapper() = default;

void Mapper::insert(const Scan& scan) {
  Impl& impl = *impl_;
  // The previous scan merges on another thread while this one is computed.
  std::thread merging;
  double merge_s = 0.0;
  std::exception_ptr merge_error;
  if (impl.double_buffered && impl.has_pending) {
    merging = std::thread([&] {
      try {
        const auto merge_start = std::chrono::steady_clock::now();
        tree_.apply_updates(impl.pending.updates, impl.parallel_merge);
        merge_s = seconds_since(merge_start);
      } catch (...) {
        merge_error = std::current_exception();
      }
    });
  }
  auto finish_merging = [&] {
    if (!merging.joinable()) return;
    merging.join();
    impl.has_pending = false;
    stats_.merge_s += merge_s;
    if (merge_error) std::rethrow_exception(merge_error);
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    impl.stage->compute(scan, impl.computing);
  } catch (...) {
    finish_merging();  // the tree then holds every scan before this one
    throw;
  }
  stats_.traverse_s += seconds_since(start);
  finish_merging();

  const detail::ScanUpdates& computed = impl.computing;
  stats_.scans += 1;
  stats_.points += scan.points_world.size();
  stats_.non_finite_points += computed.non_finite_points;
  stats_.rays += computed.rays;
  stats_.ray_steps += computed.ray_steps;
  stats_.dropped_rays += computed.dropped_rays;
  stats_.voxel_updates += computed.updates.size();
  stats_.device_traverse_s += computed.device_traverse_s;
  stats_.device_compact_s += computed.device_compact_s;

  std::swap(impl.computing, impl.pending);
  impl.has_pending = true;
  if (!impl.double_buffered) finish_pending_merge();
}

void Mapper::finish_pending_merge() const {
  if (!impl_->has_pending) return;
  const auto start = std::chrono::steady_clock::now();
  tree_.apply_updates(impl_->pending.updates, impl_->parallel_merge);
  stats_.merge_s += seconds_since(start);
  impl_->has_pending = false;
}

const Octree& Mapper::tree() const {
  finish_pending_merge();
  return tree_;
}

Octree& Mapper::tree() {
  finish_pending_merge();
  return tree_;
}


}  // namespace octoray
