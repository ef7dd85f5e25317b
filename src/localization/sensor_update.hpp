// SPDX-License-Identifier: BSD-3-Clause
// The filter's sensor update: one batch of ray casts for every particle and beam, then
// each particle's log-likelihood under the beam model.
#pragma once

#include "localization/beam_model.hpp"

#include <octoray/localization.hpp>
#include <octoray/ray_cast.hpp>

#include <vector>

namespace octoray::detail {

/// The beams of one scan the filter weighs: unit directions and measured ranges, sensor frame.
struct BeamSet {
  std::vector<Eigen::Vector3f> directions_sensor;
  std::vector<double> ranges_m;
};

/// Up to `beams` of the scan's points, evenly spaced in the scan's order (so a spinning
/// LiDAR's beams spread over its turn); points at the origin are skipped.
BeamSet pick_beams(const std::vector<Eigen::Vector3f>& points_sensor, int beams);

/// Per particle: the scan's log-likelihood and how many beams the map explains.
struct ParticleScores {
  std::vector<double> log_likelihood;
  std::vector<int> inliers;
};

class SensorUpdate {
 public:
  SensorUpdate(const Octree& map, const LocalizationOptions& options);

  /// Casts every beam from every pose (particles x beams rays, one parallel batch) and scores them.
  void score(const std::vector<Eigen::Isometry3d>& poses, const BeamSet& beams, ParticleScores& scores);

 private:
  const Octree& map_;
  BeamLikelihood likelihood_;
  RayCaster caster_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
};

}  // namespace octoray::detail
