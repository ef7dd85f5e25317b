// SPDX-License-Identifier: BSD-3-Clause
#include <octoray/mls.hpp>

#include <cmath>

namespace octoray {

float SensorModel::variance_m2(float range_m) const {
  const double sigma = sigma_at_zero_m + sigma_per_range2 * double(range_m) * double(range_m);
  return static_cast<float>(sigma * sigma);
}

std::vector<Measurement> to_measurements(const Scan& scan, const MlsConfig& config) {
  std::vector<Measurement> measurements;
  measurements.reserve(scan.points_world.size());
  const Eigen::Vector3f& origin = scan.origin_world;
  for (const Eigen::Vector3f& point : scan.points_world) {
    if (!point.allFinite()) continue;
    const Eigen::Vector3f offset = point - origin;
    const auto range = static_cast<float>(std::sqrt(double(offset.squaredNorm())));
    if (config.max_range_m >= 0.0 && range > config.max_range_m) continue;
    measurements.push_back(Measurement{point.x(), point.y(), point.z(), config.sensor.variance_m2(range)});
  }
  return measurements;
}

}  // namespace octoray
