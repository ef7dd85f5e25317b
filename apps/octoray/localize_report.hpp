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

/// Prints the `diverged ...` or `tracking ...` line.
void print_divergence(std::ostream& out, const DivergenceVerdict& verdict, const DivergenceRule& rule);

/// Prints the errors with the lines `position RMS 0.043 m` and `yaw RMS 0.8 deg`.
void print_errors(std::ostream& out, const TrajectoryErrors& errors, std::size_t scans);

}  // namespace octoray::cli
