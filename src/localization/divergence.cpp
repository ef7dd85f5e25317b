// SPDX-License-Identifier: BSD-3-Clause
// Divergence is judged from the scans alone, never from ground truth: a filter whose best
// particle cannot explain most beams for several scans has no pose worth reporting,
// however concentrated its cloud is (a cloud collapses on the least bad pose just as well).
#include <octoray/localization.hpp>

namespace octoray {

DivergenceVerdict judge_divergence(const std::vector<LocalizationStep>& steps, const DivergenceRule& rule) {
  DivergenceVerdict verdict;
  int run = 0;
  int run_start = -1;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].beams_used == 0) continue;  // a scan without beams says nothing
    const double fraction = steps[i].best_inlier_fraction;
    if (fraction < verdict.lowest_fraction) {
      verdict.lowest_fraction = fraction;
      verdict.lowest_scan = static_cast<int>(i);
    }
    if (fraction >= rule.min_inlier_fraction) {
      run = 0;
      continue;
    }
    if (run++ == 0) run_start = static_cast<int>(i);
    if (run == rule.lost_scans && !verdict.diverged) {
      verdict.diverged = true;
      verdict.first_lost_scan = run_start;
    }
  }
  return verdict;
}

}  // namespace octoray
