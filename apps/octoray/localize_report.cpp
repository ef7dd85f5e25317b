// SPDX-License-Identifier: BSD-3-Clause
#include "localize_report.hpp"

#include <iomanip>
#include <numbers>

namespace octoray::cli {

namespace {
double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }
}  // namespace

void write_tum_trajectory(std::ostream& out, const std::vector<Eigen::Isometry3d>& poses) {
  out << "# t tx ty tz qx qy qz qw (t: scan index; metres; T_world_sensor)\n";
  out << std::fixed;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d& t = poses[i].translation();
    Eigen::Quaterniond q(poses[i].linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of q, -q, so equal poses print equal
    out << i << std::setprecision(6) << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << std::setprecision(9) << ' '
        << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
}

void print_divergence(std::ostream& out, const DivergenceVerdict& verdict, const DivergenceRule& rule) {
  const auto percent = [](double fraction) { return static_cast<int>(fraction * 100.0 + 0.5); };
  if (verdict.diverged)
    out << "diverged at scan " << verdict.first_lost_scan << ": for " << rule.lost_scans
        << " scans in a row the most likely particle explained fewer than " << percent(rule.min_inlier_fraction)
        << "% of the beams (lowest " << percent(verdict.lowest_fraction) << "% at scan " << verdict.lowest_scan
        << "); the map does not explain the scans, the poses from there on are not to be trusted\n";
  else
    out << "tracking: the most likely particle explained at least " << percent(verdict.lowest_fraction)
        << "% of the beams of every scan (lowest at scan " << verdict.lowest_scan << ")\n";
}

void print_errors(std::ostream& out, const TrajectoryErrors& errors, std::size_t scans) {
  out << "errors against the .graph's own poses over scans " << errors.skip_steps << ".." << scans - 1 << " (the first "
      << errors.skip_steps << " left out for convergence):\n";
  out << std::fixed << std::setprecision(3) << "position RMS " << errors.position_rms_m << " m\n";
  out << std::setprecision(2) << "yaw RMS " << degrees(errors.yaw_rms_rad) << " deg\n";
  out << std::setprecision(2) << "rotation RMS " << degrees(errors.rotation_rms_rad) << " deg\n";
  out << std::setprecision(3) << "position max " << errors.position_max_m << " m\n";
  out << std::defaultfloat;
}

}  // namespace octoray::cli
