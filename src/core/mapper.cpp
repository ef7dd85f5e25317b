// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mapper.hpp>

#include "core/update_stage.hpp"

#include <tbb/global_control.h>

#include <chrono>
#include <stdexcept>
#include <string>

namespace octoray {

struct Mapper::Impl {
  std::unique_ptr<tbb::global_control> thread_limit;
  std::unique_ptr<detail::UpdateStage> stage;
  detail::ScanUpdates updates;
  bool parallel_merge = true;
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
  impl_->stage = make_stage(backend_, params, options.device_index);
}

Mapper::~Mapper() = default;

void Mapper::insert(const Scan& scan) {
  auto start = std::chrono::steady_clock::now();
  impl_->stage->compute(scan, impl_->updates);
  stats_.traverse_s += seconds_since(start);

  start = std::chrono::steady_clock::now();
  tree_.apply_updates(impl_->updates.updates, impl_->parallel_merge);
  stats_.merge_s += seconds_since(start);

  stats_.scans += 1;
  stats_.points += scan.points_world.size();
  stats_.non_finite_points += impl_->updates.non_finite_points;
  stats_.rays += impl_->updates.rays;
  stats_.ray_steps += impl_->updates.ray_steps;
  stats_.dropped_rays += impl_->updates.dropped_rays;
  stats_.voxel_updates += impl_->updates.updates.size();
  stats_.device_traverse_s += impl_->updates.device_traverse_s;
  stats_.device_compact_s += impl_->updates.device_compact_s;
}

}  // namespace octoray
