// SPDX-License-Identifier: BSD-3-Clause
// What `octoray localize` writes and prints: the trajectory in the TUM format, the
// divergence verdict and the errors against the .graph's own poses.
#pragma once

#include <octoray/localization.hpp>

#include <ostream>
#include <vector>

namespace octoray::cli {

/// One line a pose, `t tx ty tz qx qy qz qw`, t the scan index (TUM RGB-D benchmark format).
void write_tum_trajectory(std::ostream& out, const std::vector<Eigen::Isometry3d>& poses);

/// The filter is lost at a scan whose best particle explains fewer than
/// `min_inlier_fraction` of its beams; it diverged when that lasts `lost_scans` scans.
struct DivergenceRule {
  double min_inlier_fraction = 0.5;
  int lost_scans = 3;
};

struct DivergenceVerdict {
  bool diverged = false;
  int first_lost_scan = -1;      ///< where the run of lost scans that decided it starts
  double lowest_fraction = 1.0;  ///< over all scans with beams
  int lowest_scan = -1;
};

DivergenceVerdict judge_divergence(const std::vector<LocalizationStep>& steps, const DivergenceRule& rule);

/// Prints the `diverged ...` or `tracking ...` line.
void print_divergence(std::ostream& out, const DivergenceVerdict& verdict, const DivergenceRule& rule);

/// Prints the errors with the lines `position RMS 0.043 m` and `yaw RMS 0.8 deg`.
void print_errors(std::ostream& out, const TrajectoryErrors& errors, std::size_t scans);

}  // namespace octoray::cli
