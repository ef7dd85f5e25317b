// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace octoray {

/// @brief Mapping parameters, defaulting to OctoMap's (graph2tree's) values.
struct MapConfig {
  double resolution_m = 0.1;
  /// Rays longer than this are cut here and give no occupied endpoint; negative: unlimited.
  double max_range_m = -1.0;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
  double occupancy_threshold = 0.5;
};

/// @brief The float log-odds OctoMap derives from a MapConfig's probabilities.
struct LogOddsParams {
  float hit = 0.0f;
  float miss = 0.0f;
  float clamp_min = 0.0f;
  float clamp_max = 0.0f;
  float occupied = 0.0f;  ///< a node is occupied when its log-odds >= this
};

/// @brief log(p / (1 - p)) rounded to float, as octomap::logodds computes it.
float logodds(double probability);

/// @brief Converts every probability of `config`, as OcTree's setters do.
LogOddsParams to_log_odds(const MapConfig& config);

}  // namespace octoray
