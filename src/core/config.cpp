// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/config.hpp>
#include <octoray/key.hpp>

#include <cmath>
#include <sstream>

namespace octoray {

namespace {

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

void check_finite(const char* field, double value) {
  if (!std::isfinite(value))
    throw InvalidConfig(field, std::string(field) + " must be a finite number (got " + number(value) + ")");
}

/// graph2tree's rule for a pair of probabilities: 0 <= low < high <= 1.
void check_probability_pair(const char* low_field, double low, const char* high_field, double high) {
  check_finite(low_field, low);
  check_finite(high_field, high);
  if (!(low < high && low >= 0.0 && high <= 1.0))
    throw InvalidConfig(low_field, std::string(low_field) + ", " + high_field + ": need 0 <= " + low_field + " < " +
                                       high_field + " <= 1 (got " + number(low) + " " + number(high) + ")");
}

void check_bbx(const BoundingBox& box, double resolution_m) {
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    const std::string axis(1, axes[i]);
    check_finite("bbx", box.min_m[i]);
    check_finite("bbx", box.max_m[i]);
    if (!(box.min_m[i] <= box.max_m[i]))
      throw InvalidConfig("bbx", "bbx: min " + axis + " " + number(box.min_m[i]) + " is above max " + axis + " " +
                                     number(box.max_m[i]));
    for (float corner : {box.min_m[i], box.max_m[i]})
      if (!coord_to_key(corner, 1.0 / resolution_m))
        throw InvalidConfig("bbx", "bbx: " + axis + " " + number(corner) + " lies outside the key range at " +
                                       number(resolution_m) + " m");
  }
}

}  // namespace

void validate(const MapConfig& config) {
  check_finite("resolution_m", config.resolution_m);
  if (!(config.resolution_m > 0.0))
    throw InvalidConfig("resolution_m", "resolution_m must be positive (got " + number(config.resolution_m) + ")");
  check_finite("max_range_m", config.max_range_m);
  check_probability_pair("clamp_min", config.clamp_min, "clamp_max", config.clamp_max);
  check_probability_pair("prob_miss", config.prob_miss, "prob_hit", config.prob_hit);
  check_finite("occupancy_threshold", config.occupancy_threshold);
  if (!(config.occupancy_threshold >= 0.0 && config.occupancy_threshold <= 1.0))
    throw InvalidConfig("occupancy_threshold", "occupancy_threshold must lie in [0, 1] (got " +
                                                   number(config.occupancy_threshold) + ")");
  if (config.bbx) check_bbx(*config.bbx, config.resolution_m);
}

float logodds(double probability) {
  return static_cast<float>(std::log(probability / (1.0 - probability)));
}

LogOddsParams to_log_odds(const MapConfig& config) {
  return LogOddsParams{logodds(config.prob_hit), logodds(config.prob_miss), logodds(config.clamp_min),
                       logodds(config.clamp_max), logodds(config.occupancy_threshold)};
}

}  // namespace octoray
