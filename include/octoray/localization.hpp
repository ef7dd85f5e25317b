// SPDX-License-Identifier: BSD-3-Clause
// 6D Monte Carlo localization in an occupancy octree: a particle filter over sensor poses,
// moved by odometry, weighted by a beam model whose expected ranges are ray casts in the
// map (Thrun, Burgard, Fox, Probabilistic Robotics ch. 6 and 8; Hornung, Wurm, Bennewitz,
// IROS 2010), the casts of all particles and beams batched through one RayCaster.
#pragma once

#include <octoray/octree.hpp>
#include <octoray/ray_cast.hpp>

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

namespace octoray {

/// @brief One scan to localize: its points in the sensor frame and the pose odometry
/// reports for it. Only the change of that pose between scans moves the particles.
struct LocalizationScan {
  Eigen::Isometry3d T_world_sensor_odometry = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> points_sensor;
};

/// @brief Reads an OctoMap .graph (ScanGraph::writeBinary): each node's points as stored
/// (sensor frame) and its pose. Throws IoError naming the file for a bad file, a NaN or
/// infinite point or pose; an empty graph gives no scans (the caller decides).
std::vector<LocalizationScan> read_localization_scans(const std::filesystem::path& path);

/// @brief How uncertain one odometry step is: each axis of the step's translation gets
/// Gaussian noise of sigma translation_m + translation_fraction * |step|; roll, pitch and
/// yaw get rotation_rad + rotation_fraction * |step angle|.
struct OdometryNoise {
  double translation_m = 0.02;
  double translation_fraction = 0.1;
  double rotation_rad = 0.01;
  double rotation_fraction = 0.1;
};

/// @brief The beam model's mixture (weights need not sum to 1; they are normalized): a
/// Gaussian around the expected range (hit), an exponential before it (short: people and
/// clutter not in the map), a point mass at max range (max) and a uniform (random).
struct BeamModel {
  double hit_weight = 0.75;
  double short_weight = 0.05;
  double max_weight = 0.05;
  double random_weight = 0.15;
  double hit_sigma_m = 0.15;
  double short_rate_per_m = 0.5;
  double max_range_m = 15.0;  ///< casts stop here; a longer measurement counts as a max reading
};

/// @brief The initial cloud: Gaussian around the initial pose, standard deviations per
/// axis of position (metres) and of roll, pitch, yaw (radians, applied in the sensor frame).
struct InitialSpread {
  Eigen::Vector3d position_sigma_m{0.3, 0.3, 0.05};
  Eigen::Vector3d rotation_sigma_rad{0.02, 0.02, 0.15};
};

/// @brief Everything the filter needs besides the map and the scans.
struct LocalizationOptions {
  int particles = 500;
  int beams = 100;  ///< per scan, picked evenly over the scan's points
  OdometryNoise odometry;
  BeamModel beam;
  /// A scan's log-likelihood is scaled by this, in (0, 1], before it weighs a particle:
  /// neighbouring beams hit the same surfaces and are far from independent, and treating
  /// them as independent makes one particle take all the weight every scan (Probabilistic
  /// Robotics 6.3 and 6.4 discuss the overconfidence).
  double likelihood_exponent = 0.1;
  /// Resample when the effective sample size 1 / sum(w^2) falls below this fraction of
  /// the particles.
  double resample_below_neff_fraction = 0.5;
  /// A beam counts as explained when its range is within this many hit_sigma_m of the
  /// expected one (or both are max range). The divergence test uses the fraction.
  double inlier_sigmas = 3.0;
  std::uint64_t seed = 1;
  int threads = 0;  ///< ray-casting threads; 0: all cores. The result does not depend on it.
  /// Where the casts run (RayCasterOptions); the result does not depend on it either.
  Backend backend = Backend::tbb;
  int device_index = -1;  ///< the vulkan backend's device; -1: the best usable
};

/// @brief Noisy odometry for studies and tests: each step between consecutive poses of
/// `truth` gets Gaussian noise (sigma_m on each axis of its translation, sigma_rad on roll,
/// pitch and yaw), and the steps are chained from truth's first pose. Deterministic for a seed.
std::vector<Eigen::Isometry3d> perturb_odometry(const std::vector<Eigen::Isometry3d>& truth, double sigma_m,
                                                double sigma_rad, std::uint64_t seed);

/// @brief Checks particles >= 1, beams >= 1, every noise, sigma and weight finite and >= 0,
/// hit_sigma_m, max_range_m, short_rate_per_m, inlier_sigmas > 0, some weight > 0,
/// 0 < likelihood_exponent <= 1, 0 <= resample_below_neff_fraction <= 1, threads >= 0, device_index >= -1.
/// @throws InvalidConfig naming the field.
void validate(const LocalizationOptions& options);
/// @brief Checks every sigma finite and >= 0. @throws InvalidConfig naming the field.
void validate(const InitialSpread& spread);

/// @brief What one update gives.
struct LocalizationStep {
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();  ///< weighted mean pose
  double effective_particles = 0.0;  ///< 1 / sum(w^2) after the sensor update, before resampling
  bool resampled = false;
  /// Fraction of beams the most likely particle explains (see inlier_sigmas): near 1
  /// when the map explains the scan, low when the filter is lost or the map is wrong.
  double best_inlier_fraction = 0.0;
  double best_log_likelihood_per_beam = 0.0;
  int beams_used = 0;
};

/// @brief The particle filter. Deterministic: the same map, options, initial pose and
/// scans give the same poses on any thread count, since every random draw comes from a
/// stream seeded by (seed, step, particle) and only the ray casts run in parallel.
class ParticleFilter {
 public:
  /// Keeps a reference to `map`, which must outlive the filter and not change meanwhile.
  /// @throws InvalidConfig for bad options.
  ParticleFilter(const Octree& map, const LocalizationOptions& options);
  ~ParticleFilter();
  ParticleFilter(const ParticleFilter&) = delete;
  ParticleFilter& operator=(const ParticleFilter&) = delete;

  /// @brief Draws the particles around `T_world_sensor`, before the first scan.
  /// @throws InvalidConfig for a bad spread.
  void initialize(const Eigen::Isometry3d& T_world_sensor, const InitialSpread& spread);

  /// @brief Moves the particles by the odometry change since the previous scan (none for
  /// the first), weights them by the scan, resamples when needed, returns the estimate.
  /// A scan with no usable beam only moves the particles.
  LocalizationStep update(const LocalizationScan& scan);

  /// @brief The particles' poses and normalized weights, in particle order.
  const std::vector<Eigen::Isometry3d>& poses() const;
  const std::vector<double>& weights() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief The filter is lost at a scan whose most likely particle explains fewer than
/// `min_inlier_fraction` of its beams; it diverged when that lasts `lost_scans` scans.
struct DivergenceRule {
  double min_inlier_fraction = 0.5;
  int lost_scans = 3;
};

/// @brief Whether the filter diverged, and the worst scan.
struct DivergenceVerdict {
  bool diverged = false;
  int first_lost_scan = -1;      ///< where the run of lost scans that decided it starts
  double lowest_fraction = 1.0;  ///< best_inlier_fraction, lowest over all scans with beams
  int lowest_scan = -1;
};

/// @brief Applies `rule` to the steps of one run (scans without beams are passed over).
DivergenceVerdict judge_divergence(const std::vector<LocalizationStep>& steps, const DivergenceRule& rule);

/// @brief Pose errors of an estimate against ground truth, per step and RMS over the steps
/// from `skip_steps` on (the filter's convergence is left out).
struct TrajectoryErrors {
  std::vector<double> position_error_m;
  std::vector<double> yaw_error_rad;        ///< absolute, wrapped to [0, pi]
  std::vector<double> rotation_error_rad;   ///< angle of the relative rotation
  int skip_steps = 0;
  double position_rms_m = 0.0;
  double yaw_rms_rad = 0.0;
  double rotation_rms_rad = 0.0;
  double position_max_m = 0.0;  ///< over the same steps as the RMS
};

/// @brief Compares two trajectories of equal length (throws std::invalid_argument otherwise,
/// or when skip_steps leaves no step).
TrajectoryErrors trajectory_errors(const std::vector<Eigen::Isometry3d>& estimate,
                                   const std::vector<Eigen::Isometry3d>& truth, int skip_steps);

/// @brief Roll, pitch, yaw (radians) of a rotation as octomath::Pose6D holds them:
/// R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& rotation);
/// @brief The pose of (x, y, z) and roll, pitch, yaw in radians, R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& position_m, const Eigen::Vector3d& roll_pitch_yaw_rad);

}  // namespace octoray
