// SPDX-License-Identifier: BSD-3-Clause
// The automatic trajectory through a world's free space, apart from the ray casting.
#pragma once

#include <octoray/octree.hpp>
#include <octoray/simulate.hpp>

#include <functional>
#include <vector>

namespace octoray::detail {

/// Lays a 2D grid over `bounds` at the sensor height, keeps the cells whose centre passes
/// `is_free`, and walks the longest shortest 4-connected path of the largest free region
/// (farthest cell from a start, then farthest from that). Poses are spaced evenly along it,
/// facing along the path, and each is checked with `is_free` again (a pose between two
/// cells that fails snaps to the nearer cell). Throws std::runtime_error without free cells.
std::vector<SensorPose> plan_free_path(const std::function<bool(const Eigen::Vector3d&)>& is_free,
                                       const Bounds& bounds, const TrajectoryOptions& options);

}  // namespace octoray::detail
