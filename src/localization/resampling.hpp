// SPDX-License-Identifier: BSD-3-Clause
// Weights from log-likelihoods, the effective sample size, and low-variance resampling.
#pragma once

#include <cstddef>
#include <vector>

namespace octoray::detail {

/// weights[i] *= exp(log_likelihood[i]), normalized, computed in the log domain so that
/// a scan's large negative sums do not underflow every weight to 0.
void reweight(std::vector<double>& weights, const std::vector<double>& log_likelihood);

/// 1 / sum(w^2) of normalized weights: N for equal weights, 1 when one particle has all.
double effective_sample_size(const std::vector<double>& weights);

/// Probabilistic Robotics, table 4.4: one random offset `u0` in (0, 1] picks N evenly spaced
/// points on the cumulative weights; returns the index of the particle each one lands on.
std::vector<std::size_t> low_variance_indices(const std::vector<double>& weights, double u0);

}  // namespace octoray::detail
