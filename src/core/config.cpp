// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/config.hpp>
#include <octoray/key.hpp>

#include "core/value_checks.hpp"

#include <cmath>

namespace octoray {

namespace {

using detail::check_finite;
using detail::number_text;

/// graph2tree's rule for a pair of probabilities: 0 <= low < high <= 1.
void check_probability_pair(const char* low_field, double low, const char* high_field, double high) {
  check_finite(low_field, low);
  check_finite(high_field, high);
  if (!(low < high && low >= 0.0 && high <= 1.0))
    throw InvalidConfig(low_field, std::string(low_field) + ", " + high_field + ": need 0 <= " + low_field + " < " +
                                       high_field + " <= 1 (got " + number_text(low) + " " + number_text(high) + ")");
}

void check_bbx(const BoundingBox& box, double resolution_m) {
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    const std::string axis(1, axes[i]);
    detail::check_finite("bbx", box.min_m[i]);
    detail::check_finite("bbx", box.max_m[i]);
    if (!(box.min_m[i] <= box.max_m[i]))
      throw InvalidConfig("bbx", "bbx: min " + axis + " " + detail::number_text(box.min_m[i]) + " is above max " + axis + " " +
                                     detail::number_text(box.max_m[i]));
    for (float corner : {box.min_m[i], box.max_m[i]})
      if (!coord_to_key(corner, 1.0 / resolution_m))
        throw InvalidConfig("bbx", "bbx: " + axis + " " + detail::number_text(corner) + " lies outside the key range at " +
                                       detail::number_text(resolution_m) + " m");
  }
}

}  // namespace

void validate(const MapConfig& config) {
  detail::check_positive("resolution_m", config.resolution_m);
  check_finite("max_range_m", config.max_range_m);
  check_probability_pair("clamp_min", config.clamp_min, "clamp_max", config.clamp_max);
  check_probability_pair("prob_miss", config.prob_miss, "prob_hit", config.prob_hit);
  detail::check_within("occupancy_threshold", config.occupancy_threshold, 0.0, 1.0);
  if (config.bbx) check_bbx(*config.bbx, config.resolution_m);
}

float logodds(double probability) {
  return static_cast<float>(std::log(probability / (1.0 - probability)));
}

double probability(double log_odds) { return 1.0 - (1.0 / (1.0 + std::exp(log_odds))); }

LogOddsParams to_log_odds(const MapConfig& config) {
  return LogOddsParams{logodds(config.prob_hit), logodds(config.prob_miss), logodds(config.clamp_min),
                       logodds(config.clamp_max), logodds(config.occupancy_threshold)};
}

}  // namespace octoray
