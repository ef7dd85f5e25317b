// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's computeDiscreteUpdate: each end point moved to the centre of its voxel, one
// point per voxel, before the rays are traced (insertPointCloud's `discretize`).
#pragma once

#include <Eigen/Core>

#include <span>
#include <vector>

namespace octoray::detail {

/// Replaces `out` by one point per distinct key of `points`: the key's centre, in float.
/// Keys are taken as OctoMap's unchecked coordToKey does on x86-64: a coordinate outside
/// the key range wraps modulo 65536, and NaN or one beyond the int range gives the key
/// 32768 (the CPU's int conversion of such values is INT_MIN).
void discretize_points(std::span<const Eigen::Vector3f> points, double resolution_m,
                       std::vector<Eigen::Vector3f>& out);

}  // namespace octoray::detail
