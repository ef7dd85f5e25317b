// SPDX-License-Identifier: BSD-3-Clause
// The per-cell rules of MlsMap (see mls.hpp): the serial specification that both
// backends call, so that they compute the same floats.
#pragma once

#include <octoray/mls.hpp>

#include <cmath>
#include <span>
#include <vector>

namespace octoray::detail {

/// The config's thresholds, in the float the rules compute in.
struct PatchRules {
  float gap_m;
  float vertical_m;
  float gate_sigmas2;  ///< gate_sigmas squared
  explicit PatchRules(const MlsConfig& config);
};

/// One Kalman step: fuses (z, variance_m2) into (mean, variance).
void kalman_fuse(float& mean_m, float& variance_m2, float z_m, float z_variance_m2);

/// Incremental update of a cell's sorted patches by one measurement.
void update_cell(std::vector<Patch>& patches, float z_m, float variance_m2, const PatchRules& rules);

/// Batch creation of a cell's patches from its measurements' (z, variance) pairs, which
/// are sorted here (stably, so equal heights keep their order).
void build_cell(std::vector<std::pair<float, float>>& heights, const PatchRules& rules,
                std::vector<Patch>& patches);

/// A measurement the rules accept: finite, with a positive finite variance.
inline bool usable(const Measurement& m) {
  return std::isfinite(m.x_m) && std::isfinite(m.y_m) && std::isfinite(m.z_m) &&
         m.variance_m2 > 0.0f && std::isfinite(m.variance_m2);
}

}  // namespace octoray::detail
