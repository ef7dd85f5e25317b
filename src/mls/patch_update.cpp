// SPDX-License-Identifier: BSD-3-Clause
#include "mls/patch_update.hpp"

#include <algorithm>
#include <cmath>

namespace octoray::detail {

PatchRules::PatchRules(const MlsConfig& config)
    : gap_m(static_cast<float>(config.gap_m)),
      vertical_m(static_cast<float>(config.vertical_m)),
      gate_sigmas2(static_cast<float>(config.gate_sigmas * config.gate_sigmas)) {}

void kalman_fuse(float& mean_m, float& variance_m2, float z_m, float z_variance_m2) {
  const float sum = variance_m2 + z_variance_m2;
  const float gain = variance_m2 / sum;
  mean_m += gain * (z_m - mean_m);
  // (1 - K) * var written as var * var_z / sum: it cannot round to zero when var_z << var,
  // and a positive variance is what marks a stored patch.
  variance_m2 = variance_m2 * z_variance_m2 / sum;
}

namespace {

/// One patch spanning `low` and `high` (high's top is the higher one).
Patch merge(const Patch& low, const Patch& high, const PatchRules& rules) {
  const Patch& top = high.mean_m >= low.mean_m ? high : low;
  const float bottom = std::min(low.bottom_m(), high.bottom_m());
  const float span = top.mean_m - bottom;
  if (span > rules.vertical_m) return Patch{top.mean_m, top.variance_m2, span};
  Patch fused = low;
  kalman_fuse(fused.mean_m, fused.variance_m2, high.mean_m, high.variance_m2);
  fused.depth_m = 0.0f;
  return fused;
}

bool within_gap(const Patch& low, const Patch& high, const PatchRules& rules) {
  return high.bottom_m() - low.mean_m <= rules.gap_m;
}

/// Restores "patches more than gap_m apart" around the changed patch at `index`.
void merge_around(std::vector<Patch>& patches, std::size_t index, const PatchRules& rules) {
  while (index > 0 && within_gap(patches[index - 1], patches[index], rules)) {
    patches[index - 1] = merge(patches[index - 1], patches[index], rules);
    patches.erase(patches.begin() + static_cast<std::ptrdiff_t>(index));
    --index;
  }
  while (index + 1 < patches.size() && within_gap(patches[index], patches[index + 1], rules)) {
    patches[index] = merge(patches[index], patches[index + 1], rules);
    patches.erase(patches.begin() + static_cast<std::ptrdiff_t>(index + 1));
  }
}

}  // namespace

void update_cell(std::vector<Patch>& patches, float z_m, float variance_m2, const PatchRules& rules) {
  if (patches.empty()) {
    patches.push_back(Patch{z_m, variance_m2, 0.0f});
    return;
  }
  std::size_t closest = 0;
  float closest_distance = std::abs(z_m - patches[0].mean_m);
  for (std::size_t i = 1; i < patches.size(); ++i) {
    const float distance = std::abs(z_m - patches[i].mean_m);
    if (distance < closest_distance) {
      closest = i;
      closest_distance = distance;
    }
  }
  Patch& patch = patches[closest];
  // A vertical patch's mean is its highest point (as in batch creation): heights inside
  // its interval are explained by it and must not pull its top down, gate or not.
  const bool inside_vertical = patch.vertical() && z_m <= patch.mean_m && z_m >= patch.bottom_m();
  if (!inside_vertical &&
      closest_distance * closest_distance <= rules.gate_sigmas2 * (patch.variance_m2 + variance_m2)) {
    const float bottom = patch.bottom_m();
    kalman_fuse(patch.mean_m, patch.variance_m2, z_m, variance_m2);
    // A vertical patch keeps its observed bottom; its top is what the filter estimates.
    if (patch.depth_m > 0.0f) patch.depth_m = std::max(0.0f, patch.mean_m - bottom);
    merge_around(patches, closest, rules);
    return;
  }
  for (const Patch& other : patches) {
    if (z_m >= other.bottom_m() && z_m <= other.mean_m) return;  // already explained
  }
  const auto at = std::upper_bound(patches.begin(), patches.end(), z_m,
                                   [](float z, const Patch& p) { return z < p.mean_m; });
  const auto index = static_cast<std::size_t>(at - patches.begin());
  patches.insert(at, Patch{z_m, variance_m2, 0.0f});
  merge_around(patches, index, rules);
}

void build_cell(std::vector<std::pair<float, float>>& heights, const PatchRules& rules,
                std::vector<Patch>& patches) {
  patches.clear();
  std::stable_sort(heights.begin(), heights.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t begin = 0;
  while (begin < heights.size()) {
    std::size_t end = begin + 1;
    while (end < heights.size() && heights[end].first - heights[end - 1].first <= rules.gap_m) ++end;
    const float length = heights[end - 1].first - heights[begin].first;
    if (length > rules.vertical_m) {
      patches.push_back(Patch{heights[end - 1].first, heights[end - 1].second, length});
    } else {
      Patch fused{heights[begin].first, heights[begin].second, 0.0f};
      for (std::size_t i = begin + 1; i < end; ++i)
        kalman_fuse(fused.mean_m, fused.variance_m2, heights[i].first, heights[i].second);
      patches.push_back(fused);
    }
    begin = end;
  }
}

}  // namespace octoray::detail
