// SPDX-License-Identifier: BSD-3-Clause
// Low-variance resampling keeps a particle of weight w about N w times with spread below 1,
// where independent draws would lose good particles by chance; it needs one random number.
#include "localization/resampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octoray::detail {

void reweight(std::vector<double>& weights, const std::vector<double>& log_likelihood) {
  std::vector<double> log_weight(weights.size());
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < weights.size(); ++i) {
    log_weight[i] = std::log(weights[i]) + log_likelihood[i];
    best = std::max(best, log_weight[i]);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) sum += weights[i] = std::exp(log_weight[i] - best);
  for (double& w : weights) w /= sum;
}

double effective_sample_size(const std::vector<double>& weights) {
  double sum_squares = 0.0;
  for (double w : weights) sum_squares += w * w;
  return 1.0 / sum_squares;
}

std::vector<std::size_t> low_variance_indices(const std::vector<double>& weights, double u0) {
  const std::size_t n = weights.size();
  std::vector<std::size_t> picked(n);
  const double step = 1.0 / static_cast<double>(n);
  double target = u0 * step;  // in (0, step]
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    while (target > cumulative && i + 1 < n) cumulative += weights[++i];
    picked[m] = i;
    target += step;
  }
  return picked;
}

}  // namespace octoray::detail
