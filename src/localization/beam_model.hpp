// SPDX-License-Identifier: BSD-3-Clause
// The beam model of one range reading given the range the map predicts for it.
#pragma once

#include <octoray/localization.hpp>

namespace octoray::detail {

class BeamLikelihood {
 public:
  /// The model must be valid (validate(LocalizationOptions)).
  BeamLikelihood(const BeamModel& model, double inlier_sigmas);

  /// log p(measured | expected), both clipped to max range; a reading at max range is the
  /// max class's point mass (density 1 per metre, as Probabilistic Robotics treats it).
  double log_likelihood(double measured_m, double expected_m) const;
  /// Whether the map explains the reading: within inlier_sigmas of the expected range, or
  /// both at max range.
  bool explains(double measured_m, double expected_m) const;
  double max_range_m() const { return model_.max_range_m; }

 private:
  BeamModel model_;  // weights normalized to sum 1
  double inlier_window_m_;
  double hit_norm_;  // 1 / (sqrt(2 pi) sigma)
};

/// The range at which a ray from `origin_m` along unit `direction` enters the cube of edge
/// `voxel_m` centred on `centre_m` (0 from inside it): castRay answers the hit voxel's
/// centre, but a range sensor measures to its face.
double range_to_voxel_face(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& direction,
                           const Eigen::Vector3f& centre_m, double voxel_m);

}  // namespace octoray::detail
