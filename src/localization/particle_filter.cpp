// SPDX-License-Identifier: BSD-3-Clause
// The particle filter's loop: move by odometry, weigh by the scan, resample when the
// effective sample size drops. Resampling only when needed (Doucet et al.) keeps the
// cloud's diversity through scans that say little, such as a corridor.
#include <octoray/config.hpp>
#include <octoray/localization.hpp>

#include "localization/motion_model.hpp"
#include "localization/particle_random.hpp"
#include "localization/resampling.hpp"
#include "localization/sensor_update.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace octoray {

namespace {

/// The weighted mean pose: positions averaged, quaternions averaged after turning each
/// to the hemisphere of the best particle's (q and -q are one rotation), then normalized.
Eigen::Isometry3d weighted_mean(const std::vector<Eigen::Isometry3d>& poses, const std::vector<double>& weights,
                                std::size_t best) {
  const Eigen::Quaterniond reference(poses[best].linear());
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    position_m += weights[i] * poses[i].translation();
    Eigen::Quaterniond q(poses[i].linear());
    if (q.dot(reference) < 0.0) q.coeffs() = -q.coeffs();
    q_sum += weights[i] * q.coeffs();
  }
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  mean.linear() = Eigen::Quaterniond(q_sum).normalized().toRotationMatrix();
  mean.translation() = position_m;
  return mean;
}

/// Products of many steps drift from a rotation; a particle keeps a proper one.
void orthonormalize(Eigen::Isometry3d& pose) {
  pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
}

}  // namespace

struct ParticleFilter::Impl {
  Impl(const Octree& map, const LocalizationOptions& options) : options(options), sensor(map, options) {}

  LocalizationOptions options;
  detail::SensorUpdate sensor;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> weights;
  std::optional<Eigen::Isometry3d> previous_odometry;
  std::uint64_t step = 0;
  detail::ParticleScores scores;
};

namespace {
const LocalizationOptions& checked(const LocalizationOptions& options) {
  validate(options);
  return options;
}
}  // namespace

ParticleFilter::ParticleFilter(const Octree& map, const LocalizationOptions& options)
    : impl_(std::make_unique<Impl>(map, checked(options))) {}

ParticleFilter::~ParticleFilter() = default;

void ParticleFilter::initialize(const Eigen::Isometry3d& T_world_sensor, const InitialSpread& spread) {
  validate(spread);
  Impl& f = *impl_;
  f.poses = detail::draw_initial_cloud(T_world_sensor, spread, f.options.particles, f.options.seed);
  f.weights.assign(f.poses.size(), 1.0 / static_cast<double>(f.poses.size()));
  f.previous_odometry.reset();
  f.step = 0;
}

LocalizationStep ParticleFilter::update(const LocalizationScan& scan) {
  Impl& f = *impl_;
  if (f.poses.empty()) throw std::logic_error("ParticleFilter::update before initialize");
  ++f.step;
  if (f.previous_odometry) {
    const Eigen::Isometry3d step_sensor = f.previous_odometry->inverse() * scan.T_world_sensor_odometry;
    detail::apply_odometry(f.poses, step_sensor, f.options.odometry, f.options.seed, f.step);
    for (Eigen::Isometry3d& pose : f.poses) orthonormalize(pose);
  }
  f.previous_odometry = scan.T_world_sensor_odometry;

  LocalizationStep result;
  const detail::BeamSet beams = detail::pick_beams(scan.points_sensor, f.options.beams);
  result.beams_used = static_cast<int>(beams.ranges_m.size());
  std::size_t best = static_cast<std::size_t>(std::max_element(f.weights.begin(), f.weights.end()) - f.weights.begin());
  if (!beams.ranges_m.empty()) {
    f.sensor.score(f.poses, beams, f.scores);
    std::vector<double> tempered(f.scores.log_likelihood);
    for (double& log_likelihood : tempered) log_likelihood *= f.options.likelihood_exponent;
    detail::reweight(f.weights, tempered);
    best = static_cast<std::size_t>(
        std::max_element(f.scores.log_likelihood.begin(), f.scores.log_likelihood.end()) -
        f.scores.log_likelihood.begin());
    result.best_inlier_fraction = static_cast<double>(f.scores.inliers[best]) / static_cast<double>(result.beams_used);
    result.best_log_likelihood_per_beam = f.scores.log_likelihood[best] / static_cast<double>(result.beams_used);
  }
  result.T_world_sensor = weighted_mean(f.poses, f.weights, best);
  result.effective_particles = detail::effective_sample_size(f.weights);

  if (result.effective_particles < f.options.resample_below_neff_fraction * static_cast<double>(f.poses.size())) {
    detail::ParticleRandom random(f.options.seed, detail::RandomPurpose::resampling, f.step, 0);
    const std::vector<std::size_t> picked = detail::low_variance_indices(f.weights, random.uniform());
    std::vector<Eigen::Isometry3d> resampled(picked.size());
    for (std::size_t m = 0; m < picked.size(); ++m) resampled[m] = f.poses[picked[m]];
    f.poses = std::move(resampled);
    f.weights.assign(f.poses.size(), 1.0 / static_cast<double>(f.poses.size()));
    result.resampled = true;
  }
  return result;
}

const std::vector<Eigen::Isometry3d>& ParticleFilter::poses() const { return impl_->poses; }
const std::vector<double>& ParticleFilter::weights() const { return impl_->weights; }

}  // namespace octoray
