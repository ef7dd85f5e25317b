// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/localization.hpp>

#include "core/value_checks.hpp"

#include <cstdint>
#include <string>

namespace octoray {

namespace {

// Rays of one update at most: 64 M rays are 2 GB of rays and hits.
constexpr std::uint64_t kMaxRaysPerUpdate = std::uint64_t{1} << 26;

void check_count(const char* field, int value) {
  if (value < 1) throw InvalidConfig(field, std::string(field) + " must be at least 1 (got " + std::to_string(value) + ")");
}

}  // namespace

void validate(const LocalizationOptions& options) {
  check_count("particles", options.particles);
  check_count("beams", options.beams);
  if (static_cast<std::uint64_t>(options.particles) * static_cast<std::uint64_t>(options.beams) > kMaxRaysPerUpdate)
    throw InvalidConfig("particles", "particles x beams must be at most " + std::to_string(kMaxRaysPerUpdate) +
                                         " (got " + std::to_string(options.particles) + " x " +
                                         std::to_string(options.beams) + ")");
  detail::check_not_negative("odometry.translation_m", options.odometry.translation_m);
  detail::check_not_negative("odometry.translation_fraction", options.odometry.translation_fraction);
  detail::check_not_negative("odometry.rotation_rad", options.odometry.rotation_rad);
  detail::check_not_negative("odometry.rotation_fraction", options.odometry.rotation_fraction);
  const BeamModel& beam = options.beam;
  detail::check_not_negative("beam.hit_weight", beam.hit_weight);
  detail::check_not_negative("beam.short_weight", beam.short_weight);
  detail::check_not_negative("beam.max_weight", beam.max_weight);
  detail::check_not_negative("beam.random_weight", beam.random_weight);
  if (beam.hit_weight + beam.short_weight + beam.max_weight + beam.random_weight <= 0.0)
    throw InvalidConfig("beam.hit_weight", "the beam model's weights must not all be 0");
  detail::check_positive("beam.hit_sigma_m", beam.hit_sigma_m);
  detail::check_positive("beam.short_rate_per_m", beam.short_rate_per_m);
  detail::check_positive("beam.max_range_m", beam.max_range_m);
  detail::check_within("likelihood_exponent", options.likelihood_exponent, 0.0, 1.0);
  if (options.likelihood_exponent == 0.0)
    throw InvalidConfig("likelihood_exponent", "likelihood_exponent must be positive (got 0)");
  detail::check_within("resample_below_neff_fraction", options.resample_below_neff_fraction, 0.0, 1.0);
  detail::check_positive("inlier_sigmas", options.inlier_sigmas);
  if (options.threads < 0)
    throw InvalidConfig("threads", "threads must be at least 0 (got " + std::to_string(options.threads) + ")");
  if (options.device_index < -1)
    throw InvalidConfig("device_index", "device_index must be -1 (the best usable) or a device number (got " +
                                            std::to_string(options.device_index) + ")");
}

void validate(const InitialSpread& spread) {
  static const char* const kPosition[] = {"position_sigma_m.x", "position_sigma_m.y", "position_sigma_m.z"};
  static const char* const kRotation[] = {"rotation_sigma_rad.roll", "rotation_sigma_rad.pitch",
                                          "rotation_sigma_rad.yaw"};
  for (int axis = 0; axis < 3; ++axis) {
    detail::check_not_negative(kPosition[axis], spread.position_sigma_m[axis]);
    detail::check_not_negative(kRotation[axis], spread.rotation_sigma_rad[axis]);
  }
}

}  // namespace octoray
