// SPDX-License-Identifier: BSD-3-Clause
// Odometry noise grows with the step (Probabilistic Robotics' odometry model, here in 6D
// and per axis): a robot that stands still gets only the constant part, which keeps the
// cloud from collapsing to one pose after resampling.
#include <octoray/localization.hpp>

#include "localization/motion_model.hpp"
#include "localization/particle_random.hpp"

namespace octoray::detail {

Eigen::Vector3d normal3(ParticleRandom& random) {
  // Three statements, so the draws are taken in x, y, z order on every compiler.
  const double x = random.normal();
  const double y = random.normal();
  const double z = random.normal();
  return {x, y, z};
}

Eigen::Matrix3d small_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<Eigen::Isometry3d> draw_initial_cloud(const Eigen::Isometry3d& center, const InitialSpread& spread,
                                                  int count, std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(count), center);
  for (int i = 0; i < count; ++i) {
    ParticleRandom random(seed, RandomPurpose::initial_cloud, 0, static_cast<std::uint64_t>(i));
    const Eigen::Vector3d offset_m = spread.position_sigma_m.cwiseProduct(normal3(random));
    const Eigen::Vector3d rpy_rad = spread.rotation_sigma_rad.cwiseProduct(normal3(random));
    Eigen::Isometry3d& pose = poses[static_cast<std::size_t>(i)];
    pose.translation() += offset_m;
    pose.linear() = pose.linear() * small_rotation(rpy_rad);
  }
  return poses;
}

void apply_odometry(std::vector<Eigen::Isometry3d>& poses, const Eigen::Isometry3d& step_sensor,
                    const OdometryNoise& noise, std::uint64_t seed, std::uint64_t step) {
  const double distance_m = step_sensor.translation().norm();
  const double angle_rad = Eigen::AngleAxisd(step_sensor.linear()).angle();
  const double translation_sigma_m = noise.translation_m + noise.translation_fraction * distance_m;
  const double rotation_sigma_rad = noise.rotation_rad + noise.rotation_fraction * angle_rad;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ParticleRandom random(seed, RandomPurpose::motion, step, i);
    Eigen::Isometry3d noisy = step_sensor;
    noisy.translation() += translation_sigma_m * normal3(random);
    noisy.linear() = step_sensor.linear() * small_rotation(rotation_sigma_rad * normal3(random));
    poses[i] = poses[i] * noisy;
  }
}

}  // namespace octoray::detail

namespace octoray {

std::vector<Eigen::Isometry3d> perturb_odometry(const std::vector<Eigen::Isometry3d>& truth, double sigma_m,
                                                double sigma_rad, std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> odometry;
  if (truth.empty()) return odometry;
  odometry.push_back(truth.front());
  for (std::size_t i = 1; i < truth.size(); ++i) {
    detail::ParticleRandom random(seed, detail::RandomPurpose::odometry_perturbation, i, 0);
    Eigen::Isometry3d step = truth[i - 1].inverse() * truth[i];
    step.translation() += sigma_m * detail::normal3(random);
    step.linear() = step.linear() * detail::small_rotation(sigma_rad * detail::normal3(random));
    odometry.push_back(odometry.back() * step);
  }
  return odometry;
}

}  // namespace octoray
