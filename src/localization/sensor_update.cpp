// SPDX-License-Identifier: BSD-3-Clause
// Unknown space counts as free (as the simulator and a map's unexplored rooms see it), so a
// cast ends only on an occupied voxel or at max range. Only the casts run in parallel: the
// sums are per particle in beam order, so the scores do not depend on the thread count.
#include "localization/sensor_update.hpp"

#include <octoray/octree.hpp>

namespace octoray::detail {

BeamSet pick_beams(const std::vector<Eigen::Vector3f>& points_sensor, int beams) {
  std::vector<std::size_t> usable;
  usable.reserve(points_sensor.size());
  for (std::size_t i = 0; i < points_sensor.size(); ++i)
    if (points_sensor[i].squaredNorm() > 0.0f) usable.push_back(i);
  const std::size_t count = std::min(usable.size(), static_cast<std::size_t>(beams));
  BeamSet set;
  set.directions_sensor.reserve(count);
  set.ranges_m.reserve(count);
  for (std::size_t j = 0; j < count; ++j) {
    // The middle of the j-th of `count` equal slices of the usable points.
    const Eigen::Vector3f& p = points_sensor[usable[(2 * j + 1) * usable.size() / (2 * count)]];
    const double range_m = p.cast<double>().norm();
    set.directions_sensor.push_back((p.cast<double>() / range_m).cast<float>());
    set.ranges_m.push_back(range_m);
  }
  return set;
}

SensorUpdate::SensorUpdate(const Octree& map, const LocalizationOptions& options)
    : map_(map), likelihood_(options.beam, options.inlier_sigmas), caster_(RayCasterOptions{options.backend, options.threads, options.device_index}) {
  caster_.assume_unchanged(map_);  // the filter's map does not change while it lives
}

void SensorUpdate::score(const std::vector<Eigen::Isometry3d>& poses, const BeamSet& beams, ParticleScores& scores) {
  const std::size_t beam_count = beams.ranges_m.size();
  rays_.resize(poses.size() * beam_count);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Matrix3f R = poses[i].linear().cast<float>();
    const Eigen::Vector3f origin_m = poses[i].translation().cast<float>();
    for (std::size_t b = 0; b < beam_count; ++b) {
      Ray& ray = rays_[b * poses.size() + i];
      ray.origin_m = origin_m;
      ray.direction = R * beams.directions_sensor[b];
    }
  }
  const double max_m = likelihood_.max_range_m();
  caster_.cast(map_, rays_, /*ignore_unknown=*/true, max_m, hits_);

  scores.log_likelihood.assign(poses.size(), 0.0);
  scores.inliers.assign(poses.size(), 0);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    double sum = 0.0;
    int inliers = 0;
    for (std::size_t b = 0; b < beam_count; ++b) {
      const Ray& ray = rays_[b * poses.size() + i];
      const RayHit& hit = hits_[b * poses.size() + i];
      const double expected_m =
          hit.hit ? range_to_voxel_face(ray.origin_m, ray.direction.normalized(), hit.end_m, map_.resolution_m()) : max_m;
      sum += likelihood_.log_likelihood(beams.ranges_m[b], expected_m);
      inliers += likelihood_.explains(beams.ranges_m[b], expected_m);
    }
    scores.log_likelihood[i] = sum;
    scores.inliers[i] = inliers;
  }
}

}  // namespace octoray::detail
