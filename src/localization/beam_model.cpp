// SPDX-License-Identifier: BSD-3-Clause
// Probabilistic Robotics, table 6.2 (beam_range_finder_model), with the hit Gaussian's
// truncation to [0, max] left out: it changes a beam's likelihood by a factor near 1
// that is nearly the same for every particle.
#include "localization/beam_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace octoray::detail {

BeamLikelihood::BeamLikelihood(const BeamModel& model, double inlier_sigmas) : model_(model) {
  const double sum = model.hit_weight + model.short_weight + model.max_weight + model.random_weight;
  model_.hit_weight /= sum;
  model_.short_weight /= sum;
  model_.max_weight /= sum;
  model_.random_weight /= sum;
  inlier_window_m_ = inlier_sigmas * model.hit_sigma_m;
  hit_norm_ = 1.0 / (std::sqrt(2.0 * std::numbers::pi) * model.hit_sigma_m);
}

double BeamLikelihood::log_likelihood(double measured_m, double expected_m) const {
  const double max_m = model_.max_range_m;
  const double z = std::min(measured_m, max_m);
  const double z_expected = std::min(expected_m, max_m);
  const double error = (z - z_expected) / model_.hit_sigma_m;
  double p = model_.hit_weight * hit_norm_ * std::exp(-0.5 * error * error);
  if (z < z_expected) {
    const double rate = model_.short_rate_per_m;
    // The exponential is normalized over [0, expected]; at expected == 0 it has no support.
    const double norm = 1.0 - std::exp(-rate * z_expected);
    if (norm > 0.0) p += model_.short_weight * rate * std::exp(-rate * z) / norm;
  }
  if (z >= max_m) p += model_.max_weight;
  if (z < max_m) p += model_.random_weight / max_m;
  return std::log(std::max(p, std::numeric_limits<double>::min()));
}

bool BeamLikelihood::explains(double measured_m, double expected_m) const {
  const double max_m = model_.max_range_m;
  if (measured_m >= max_m && expected_m >= max_m) return true;
  return std::abs(std::min(measured_m, max_m) - std::min(expected_m, max_m)) <= inlier_window_m_;
}

double range_to_voxel_face(const Eigen::Vector3f& origin_m, const Eigen::Vector3f& direction,
                           const Eigen::Vector3f& centre_m, double voxel_m) {
  // Slab test: the entry is the largest of the three axes' near-plane distances.
  const double half_m = 0.5 * voxel_m;
  double entry_m = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = direction[axis];
    if (d == 0.0) continue;
    const double near_plane = centre_m[axis] - (d > 0.0 ? half_m : -half_m);
    entry_m = std::max(entry_m, (near_plane - origin_m[axis]) / d);
  }
  return entry_m;
}

}  // namespace octoray::detail
