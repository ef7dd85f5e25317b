// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/simulate.hpp>

#include "core/value_checks.hpp"

#include <string>

namespace octoray {

void validate(const LidarModel& model) {
  if (model.beams < 1) throw InvalidConfig("beams", "beams must be at least 1 (got " + std::to_string(model.beams) + ")");
  if (model.azimuths < 1)
    throw InvalidConfig("azimuths", "azimuths must be at least 1 (got " + std::to_string(model.azimuths) + ")");
  if (static_cast<std::uint64_t>(model.beams) * static_cast<std::uint64_t>(model.azimuths) > kMaxBeamsPerScan)
    throw InvalidConfig("beams", "beams x azimuths must be at most " + std::to_string(kMaxBeamsPerScan) + " (got " +
                                     std::to_string(model.beams) + " x " + std::to_string(model.azimuths) + ")");
  detail::check_within("fov_min_deg", model.fov_min_deg, -90.0, 90.0);
  detail::check_within("fov_max_deg", model.fov_max_deg, model.fov_min_deg, 90.0);
  detail::check_positive("max_range_m", model.max_range_m);
  detail::check_not_negative("range_noise_m", model.range_noise_m);
}

void validate(const TrajectoryOptions& options) {
  if (options.scans < 1 || options.scans > kMaxTrajectoryScans)
    throw InvalidConfig("scans", "scans must lie in [1, " + std::to_string(kMaxTrajectoryScans) + "] (got " +
                                     std::to_string(options.scans) + ")");
  detail::check_finite("sensor_height_m", options.sensor_height_m);
  detail::check_positive("grid_step_m", options.grid_step_m);
  detail::check_not_negative("clearance_m", options.clearance_m);
}

}  // namespace octoray
