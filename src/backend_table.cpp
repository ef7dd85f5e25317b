// SPDX-License-Identifier: BSD-3-Clause
// The backend table: one row per backend, the only place that names every backend's folder.
#include "core/backend_table.hpp"
#include "core/serial_stage.hpp"
#include "tbb/tbb_stage.hpp"
#ifdef OCTORAY_HAVE_VULKAN
#include "vulkan/vulkan_backend.hpp"
#include "vulkan/vulkan_ray_caster.hpp"
#endif

namespace octoray::detail {

namespace {

std::string runs_anywhere() { return {}; }
AutoOffer always_taken() { return {true, {}}; }

std::unique_ptr<UpdateStage> serial_stage(const StageOptions& options) { return make_serial_stage(options.traversal); }
std::unique_ptr<UpdateStage> tbb_stage(const StageOptions& options) {
  return make_tbb_stage(options.traversal, options.threads);
}

#ifdef OCTORAY_HAVE_VULKAN
std::unique_ptr<UpdateStage> vulkan_stage(const StageOptions& options) {
  return make_vulkan_stage(options.traversal, options.device_index);
}
#else
std::string vulkan_not_built() { return "this build has no Vulkan backend (OCTORAY_WITH_VULKAN=OFF)"; }
AutoOffer vulkan_refused() { return {false, "no Vulkan GPU: " + vulkan_not_built()}; }
#endif

constexpr BackendEntry kTable[] = {
    // backend, name, help, unavailable reason, stage, double buffered, parallel merge, bbx limit, auto rank, auto offer,
    // devices, ray caster
    {Backend::serial, "serial", "the reference, one ray at a time on one thread", runs_anywhere, serial_stage, false,
     false, true, 0, nullptr, nullptr, nullptr},
    {Backend::tbb, "tbb",
     "TBB on the CPU's cores, with AVX2 several rays at a time (the fastest on one core too: --threads 1)",
     runs_anywhere, tbb_stage, false, true, true, 1, always_taken, nullptr, nullptr},
#ifdef OCTORAY_HAVE_VULKAN
    {Backend::vulkan, "vulkan", "a Vulkan GPU, or lavapipe on the CPU", vulkan_unavailable_reason, vulkan_stage, true,
     true, false, 2, vulkan_auto_offer, list_vulkan_devices, make_vulkan_ray_caster},
#else
    {Backend::vulkan, "vulkan", "a Vulkan GPU, not in this build", vulkan_not_built, nullptr, true, true, false, 2,
     vulkan_refused, nullptr, nullptr},
#endif
};

}  // namespace

std::span<const BackendEntry> backend_table() { return kTable; }

}  // namespace octoray::detail
