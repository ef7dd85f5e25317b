// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mls.hpp>

#include "core/value_checks.hpp"

namespace octoray {

void validate(const MlsConfig& config) {
  detail::check_positive("resolution_m", config.resolution_m);
  detail::check_positive("gap_m", config.gap_m);
  detail::check_not_negative("vertical_m", config.vertical_m);
  detail::check_positive("gate_sigmas", config.gate_sigmas);
  detail::check_finite("max_range_m", config.max_range_m);
  detail::check_positive("robot_height_m", config.robot_height_m);
  detail::check_not_negative("sensor.sigma_at_zero_m", config.sensor.sigma_at_zero_m);
  detail::check_not_negative("sensor.sigma_per_range2", config.sensor.sigma_per_range2);
}

}  // namespace octoray
