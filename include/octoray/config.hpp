// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>

namespace octoray {

/// @brief An axis-aligned box in metres, corners included.
struct BoundingBox {
  Eigen::Vector3f min_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f max_m = Eigen::Vector3f::Zero();
};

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
  /// OctoMap's bounding-box limit (setBBXMin/Max + useBBXLimit): only end points inside
  /// the box and within max range count, each with the free voxels of its ray walked back
  /// from the end while inside the box. Not on the vulkan backend.
  std::optional<BoundingBox> bbx;
  /// insertPointCloud's `discretize`: each end point moves to its voxel's centre, one
  /// point per voxel, before the rays are traced.
  bool discretize = false;
  /// insertPointCloud's `lazy_eval`: inner nodes are neither pruned nor updated until
  /// Octree::update_inner_occupancy() is called.
  bool lazy_eval = false;
};

/// @brief A parameter out of range; field() names the member (as "clamp_min").
class InvalidConfig : public std::invalid_argument {
 public:
  InvalidConfig(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// @brief Checks what graph2tree checks, and that every value is a finite number:
/// resolution_m > 0, max_range_m finite (negative: unlimited),
/// 0 <= prob_miss < prob_hit <= 1, 0 <= clamp_min < clamp_max <= 1 and
/// 0 <= occupancy_threshold <= 1; a bounding box of finite corners, min <= max on each
/// axis, both inside the key range. @throws InvalidConfig saying which value and why.
void validate(const MapConfig& config);

/// @brief The float log-odds OctoMap derives from a MapConfig's probabilities.
struct LogOddsParams {
  float hit = 0.0f;
  float miss = 0.0f;
  float clamp_min = 0.0f;
  float clamp_max = 0.0f;
  float occupied = 0.0f;  ///< a node is occupied when its log-odds >= this
  friend bool operator==(const LogOddsParams&, const LogOddsParams&) = default;
};

/// @brief log(p / (1 - p)) rounded to float, as octomap::logodds computes it.
float logodds(double probability);

/// @brief 1 - 1 / (1 + exp(log_odds)), as octomap::probability; inverse of logodds.
double probability(double log_odds);

/// @brief Converts every probability of `config`, as OcTree's setters do.
LogOddsParams to_log_odds(const MapConfig& config);

}  // namespace octoray
