// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/config.hpp>

#include <cmath>

namespace octoray {

float logodds(double probability) {
  return static_cast<float>(std::log(probability / (1.0 - probability)));
}

LogOddsParams to_log_odds(const MapConfig& config) {
  return LogOddsParams{logodds(config.prob_hit), logodds(config.prob_miss), logodds(config.clamp_min),
                       logodds(config.clamp_max), logodds(config.occupancy_threshold)};
}

}  // namespace octoray
