// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's per-leaf occupancy update: the early exit at the clamp bound and the clamped
// add (OccupancyOcTreeBase::updateNode / updateNodeLogOdds).
#pragma once

#include <octoray/config.hpp>

namespace octoray::detail {

/// OctoMap's early exit: the node found is already at the bound the update moves to.
inline bool at_bound(float log_odds, float delta, const LogOddsParams& p) {
  return (delta >= 0 && log_odds >= p.clamp_max) || (delta <= 0 && log_odds <= p.clamp_min);
}

inline float add_clamped(float log_odds, float delta, const LogOddsParams& p) {
  log_odds += delta;
  if (log_odds < p.clamp_min) return p.clamp_min;
  if (log_odds > p.clamp_max) return p.clamp_max;
  return log_odds;
}

}  // namespace octoray::detail
